// A small quadrotor as a LiDAR sees it: a few thin solids whose projected
// area, a few hundredths of a square metre from the side and about a fifth
// from above, is why a target at 10-25 m gets only 1-2 returns per scan.
#ifndef UAVTRACK_SIM_QUADROTOR_H_
#define UAVTRACK_SIM_QUADROTOR_H_

#include <vector>

#include "absl/status/statusor.h"
#include "lib/sim/shapes.h"

namespace uavtrack::sim {

// The airframe's shapes in its body frame: origin at the centre, x forward,
// z up.
struct QuadrotorModel {
  std::vector<Shape> parts;
};

// An F450-like airframe (450 mm motor-to-motor diagonal, the paper's target):
// a 0.15 x 0.15 x 0.07 m body, two crossed 0.45 m arms along the diagonals
// (x shape, so x points between two arms), and a 0.12 m-radius rotor disk
// above each motor. Every length is multiplied by `scale`, the wanted
// diagonal over 0.45 m (about 0.22 for a DJI Tello, 0.9 for an Autel EVO).
// InvalidArgument unless scale is positive and finite.
absl::StatusOr<QuadrotorModel> MakeQuadrotor(double scale = 1.0);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_QUADROTOR_H_

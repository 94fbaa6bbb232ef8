// Targets shared by the simulator's tests.
#ifndef UAVTRACK_TESTS_SIM_TEST_TARGETS_H_
#define UAVTRACK_TESTS_SIM_TEST_TARGETS_H_

#include <cstdint>

#include <Eigen/Core>

#include "lib/sim/quadrotor.h"
#include "lib/sim/scene.h"

namespace uavtrack::sim {

// The F450 airframe at full scale, at a position with a yaw in radians.
inline Target QuadrotorAt(int64_t id, const Eigen::Vector3d& position, double yaw = 0.0) {
  return Target{id, *MakeQuadrotor(1.0), position, yaw};
}

}  // namespace uavtrack::sim

#endif  // UAVTRACK_TESTS_SIM_TEST_TARGETS_H_

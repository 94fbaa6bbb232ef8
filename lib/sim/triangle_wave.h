// A back-and-forth motion at constant speed: an emitter's elevation swing, a
// pedestrian pacing a street.
#ifndef UAVTRACK_SIM_TRIANGLE_WAVE_H_
#define UAVTRACK_SIM_TRIANGLE_WAVE_H_

#include <cmath>

namespace uavtrack::sim {

// Period 1: rises linearly from 0 at phase 0 to 1 at phase 0.5 and falls back
// to 0 at phase 1. Any finite phase, negative included.
inline double TriangleWave(double phase) {
  const double f = phase - std::floor(phase);
  return f < 0.5 ? 2.0 * f : 2.0 - 2.0 * f;
}

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_TRIANGLE_WAVE_H_

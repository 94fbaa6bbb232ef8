#include "lib/sim/mid360_pattern.h"

#include <cmath>

#include "lib/sim/triangle_wave.h"

namespace uavtrack::sim {
namespace {

constexpr int kEmitters = 4;
constexpr int64_t kShotPeriodNs = kMid360FramePeriodNs / kMid360PointsPerFrame;
constexpr double kRevolutionsPerSecond = 10.0;
// 0.4 * f = 180.618: in one frame (0.1 s) the quarter-period lattice of the
// four emitters advances by 180 whole periods plus the golden fraction 0.618.
constexpr double kElevationSwingHz = (180.0 + 0.618034) / 0.4;

}  // namespace

bool InMid360FieldOfView(const Eigen::Vector3d& p_sensor) {
  const double elevation_deg =
      std::atan2(p_sensor.z(), std::hypot(p_sensor.x(), p_sensor.y())) /
      kDegToRad;
  return elevation_deg >= kMid360MinElevationDeg &&
         elevation_deg <= kMid360MaxElevationDeg;
}

std::vector<PatternDirection> Mid360Pattern::NextFrame() {
  std::vector<PatternDirection> frame(kMid360PointsPerFrame);
  const int64_t first_shot = frames_emitted_ * kMid360PointsPerFrame;
  for (int i = 0; i < kMid360PointsPerFrame; ++i) {
    const int64_t shot = first_shot + i;
    const int emitter = static_cast<int>(shot % kEmitters);
    const double t = static_cast<double>(shot * kShotPeriodNs) * 1e-9;
    const double azimuth =
        2.0 * M_PI * (kRevolutionsPerSecond * t + emitter / double{kEmitters});
    // The phase offset puts emitter e a quarter period (times e) ahead of
    // emitter 0 at the same azimuth, undoing the lag of its 90-degree
    // azimuth offset.
    const double phase =
        kElevationSwingHz * t +
        emitter * (1.0 + kElevationSwingHz / kRevolutionsPerSecond) / kEmitters;
    const double elevation =
        kDegToRad * (kMid360MinElevationDeg +
                     (kMid360MaxElevationDeg - kMid360MinElevationDeg) *
                         TriangleWave(phase));
    frame[i].direction = {std::cos(elevation) * std::cos(azimuth),
                          std::cos(elevation) * std::sin(azimuth),
                          std::sin(elevation)};
    frame[i].time_offset_ns = static_cast<uint32_t>(i * kShotPeriodNs);
  }
  ++frames_emitted_;
  return frame;
}

}  // namespace uavtrack::sim

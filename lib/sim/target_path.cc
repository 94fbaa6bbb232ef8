#include "lib/sim/target_path.h"

#include <cmath>
#include <cstdint>
#include <utility>

#include "lib/sim/triangle_wave.h"

namespace uavtrack::sim {

TargetPath FixedPath(const Eigen::Vector3d& position) {
  return [position](double) { return position; };
}

TargetPath PatrolPath(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double speed_mps,
                      double start_fraction) {
  // One round trip is two lengths; the triangle wave's rising half is the
  // way out.
  const double round_trip_s = 2.0 * (to - from).norm() / speed_mps;
  const double start_phase = 0.5 * start_fraction;
  return [=](double t_s) {
    return Eigen::Vector3d(from + TriangleWave(start_phase + t_s / round_trip_s) * (to - from));
  };
}

TargetPath CirclePath(const Eigen::Vector3d& centre, double radius_m, double period_s,
                      double phase_rad) {
  return [=](double t_s) {
    const double angle = 2.0 * M_PI * t_s / period_s + phase_rad;
    return Eigen::Vector3d(centre + radius_m * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0));
  };
}

TargetPath FigureEightPath(const Eigen::Vector3d& centre, double half_length_m, double width_m,
                           double period_s, double phase_rad) {
  return [=](double t_s) {
    const double angle = 2.0 * M_PI * t_s / period_s + phase_rad;
    return Eigen::Vector3d(centre + Eigen::Vector3d(half_length_m * std::sin(angle),
                                                    width_m * std::sin(angle) * std::cos(angle), 0.0));
  };
}

TargetPath Oscillation(const Eigen::Vector3d& amplitude, double period_s, double phase_rad) {
  return [=](double t_s) {
    return Eigen::Vector3d(amplitude * std::cos(2.0 * M_PI * t_s / period_s + phase_rad));
  };
}

TargetPath Sum(TargetPath a, TargetPath b) {
  return [a = std::move(a), b = std::move(b)](double t_s) { return Eigen::Vector3d(a(t_s) + b(t_s)); };
}

TargetPath RecordedPath(MocapTrack track, const Eigen::Vector3d& offset, double time_shift_s) {
  const int64_t shift_ns = std::llround(time_shift_s * 1e9);
  return [track = std::move(track), offset, shift_ns](double t_s) {
    const int64_t t_ns = track.start_ns() + shift_ns + std::llround(t_s * 1e9);
    return Eigen::Vector3d(track.PositionAtMirrored(t_ns) + offset);
  };
}

}  // namespace uavtrack::sim

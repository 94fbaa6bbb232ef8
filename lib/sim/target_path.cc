#include "lib/sim/target_path.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>


namespace uavtrack::sim {

TargetPath FixedPath(const Eigen::Vector3d& position) {
  return [position](double) { return position; };
}

TargetPath PatrolPath(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double mean_speed_mps,
                      double start_fraction) {
  const double round_trip_s = 2.0 * (to - from).norm() / mean_speed_mps;
  // The phase in [0, pi] at which (1 - cos) / 2 equals start_fraction.
  const double start_phase = std::acos(1.0 - 2.0 * std::clamp(start_fraction, 0.0, 1.0));
  return [=](double t_s) {
    const double along = 0.5 * (1.0 - std::cos(2.0 * M_PI * t_s / round_trip_s + start_phase));
    return Eigen::Vector3d(from + along * (to - from));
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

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

TargetPath Turned(TargetPath path, double yaw_rad, const Eigen::Vector3d& offset) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  return [path = std::move(path), c, s, offset](double t_s) {
    const Eigen::Vector3d p = path(t_s);
    return Eigen::Vector3d(c * p.x() - s * p.y() + offset.x(), s * p.x() + c * p.y() + offset.y(), p.z() + offset.z());
  };
}

namespace {

// The paused path's clock at scenario time t_s (WithHover): the integral of
// a rate that falls from 1 to 0 over the ramp before `start`, stays 0 for
// `duration` and rises back to 1 over the ramp after.
double HoverClock(double t_s, double start, double duration) {
  constexpr double r = kHoverRampS;
  const double t1 = start - r;
  if (t_s <= t1) return t_s;
  if (t_s < start) {
    const double u = t_s - t1;
    return t1 + 0.5 * (u + r / M_PI * std::sin(M_PI * u / r));
  }
  if (t_s <= start + duration) return t1 + r / 2;
  if (t_s < start + duration + r) {
    const double u = t_s - start - duration;
    return t1 + r / 2 + 0.5 * (u - r / M_PI * std::sin(M_PI * u / r));
  }
  return t_s - duration - r;
}

// 0 outside the hover, rising as (1 - cos) / 2 to 1 over `fade` seconds
// after its start and falling likewise before its end.
double HoverFade(double t_s, double start, double duration) {
  const double u = t_s - start;
  if (u <= 0.0 || u >= duration) return 0.0;
  const double fade = std::min(1.0, duration / 3.0);
  const double edge = std::min({u, duration - u, fade});
  return 0.5 * (1.0 - std::cos(M_PI * edge / fade));
}

}  // namespace

TargetPath WithHover(TargetPath path, double start_s, double duration_s, const HoverJitter& jitter) {
  return [path = std::move(path), start_s, duration_s, jitter](double t_s) {
    Eigen::Vector3d p = path(HoverClock(t_s, start_s, duration_s));
    const double fade = HoverFade(t_s, start_s, duration_s);
    if (fade == 0.0) return p;
    const double u = t_s - start_s;
    for (int axis = 0; axis < 3; ++axis) {
      p[axis] += fade * jitter.amplitude_m[axis] *
                 std::sin(2.0 * M_PI * u / jitter.period_s[axis] + jitter.phase_rad[axis]);
    }
    return p;
  };
}

TargetPath RecordedPath(MocapTrack track, const Eigen::Vector3d& offset, double time_shift_s) {
  const int64_t shift_ns = std::llround(time_shift_s * 1e9);
  return [track = std::move(track), offset, shift_ns](double t_s) {
    const int64_t t_ns = track.start_ns() + shift_ns + std::llround(t_s * 1e9);
    return Eigen::Vector3d(track.PositionAtMirrored(t_ns) + offset);
  };
}

}  // namespace uavtrack::sim

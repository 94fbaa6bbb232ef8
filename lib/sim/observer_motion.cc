#include "lib/sim/observer_motion.h"

#include <cmath>
#include <utility>

#include <Eigen/Geometry>

namespace uavtrack::sim {

ObserverMotion SwayingFlight(TargetPath path, const HoverSway& sway) {
  return [path = std::move(path), sway](double t_s) {
    Pose body;
    body.position = path(t_s);
    // std::sin per axis, not Eigen's vectorised sin: the same numbers on
    // every build.
    for (int axis = 0; axis < 3; ++axis) {
      body.position[axis] +=
          sway.drift_amplitude_m[axis] *
          std::sin(2.0 * M_PI * t_s / sway.drift_period_s[axis] + sway.drift_phase_rad[axis]);
    }
    const double roll = sway.tilt_amplitude_rad * std::sin(2.0 * M_PI * t_s / sway.roll_period_s);
    const double pitch =
        sway.tilt_amplitude_rad * std::sin(2.0 * M_PI * t_s / sway.pitch_period_s + sway.pitch_phase_rad);
    double yaw = sway.initial_yaw_rad + sway.yaw_rate_rad_per_s * t_s;
    if (sway.yaw_swing_amplitude_rad != 0.0) {
      yaw += sway.yaw_swing_amplitude_rad * std::sin(2.0 * M_PI * t_s / sway.yaw_swing_period_s + sway.yaw_swing_phase_rad);
    }
    body.orientation =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    return body;
  };
}

}  // namespace uavtrack::sim

// How the observer UAV moves: its body pose in G at any instant. A real
// multirotor never holds perfectly still: it drifts by decimetres, sways by a
// degree or two and turns slowly, and each of these moves every static
// object through the scan. The motion is written to the log as the ego pose,
// exactly as a flight controller would report it.
#ifndef UAVTRACK_SIM_OBSERVER_MOTION_H_
#define UAVTRACK_SIM_OBSERVER_MOTION_H_

#include <functional>

#include "lib/core/pose.h"
#include "lib/sim/target_path.h"

namespace uavtrack::sim {

// The body frame (x forward, z up) in G as a function of t_s >= 0.
using ObserverMotion = std::function<Pose(double t_s)>;

struct HoverSway {
  // Drift about the commanded position: amplitude * sin(2 pi t / period +
  // phase) per axis, with periods that share no common factor so that the
  // pattern never repeats within a scenario.
  Eigen::Vector3d drift_amplitude_m{0.3, 0.25, 0.15};
  Eigen::Vector3d drift_period_s{23.0, 31.0, 17.0};
  Eigen::Vector3d drift_phase_rad{0.0, 1.0, 2.0};
  // Roll and pitch sway: amplitude * sin(2 pi t / period + phase).
  double tilt_amplitude_rad = 1.5 * M_PI / 180.0;
  double roll_period_s = 7.0;
  double pitch_period_s = 11.0;
  double pitch_phase_rad = 0.5;
  // A slow constant turn; yaw = initial + rate t.
  double yaw_rate_rad_per_s = 2.0 * M_PI / 180.0;
  double initial_yaw_rad = 0.0;
  // Slow turns back and forth on top of that: yaw += amplitude * sin(2 pi t
  // / period + phase). None by default.
  double yaw_swing_amplitude_rad = 0.0;
  double yaw_swing_period_s = 60.0;
  double yaw_swing_phase_rad = 0.0;
};

// Flying `path` (a hover when the path is fixed) with `sway` on top: yaw,
// then pitch, then roll (intrinsic z-y-x).
ObserverMotion SwayingFlight(TargetPath path, const HoverSway& sway = {});

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_OBSERVER_MOTION_H_

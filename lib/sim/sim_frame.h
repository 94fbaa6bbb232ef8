// One simulated scan with everything an evaluation needs to score it: the
// points, the ego pose, where each target really was and how many of the
// points it gave.
#ifndef UAVTRACK_SIM_SIM_FRAME_H_
#define UAVTRACK_SIM_SIM_FRAME_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/core/ground_truth.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"
#include "lib/sim/lidar_model.h"
#include "lib/sim/scene.h"

namespace uavtrack::sim {

struct SimFrame {
  Scan scan;
  // L in G at scan.t_ns as the log reports it: the ego pose, with whatever
  // error the scenario gives it (pose_noise.h).
  Pose sensor_pose;
  // L in G at scan.t_ns as it was: the pose the scan was rendered from and
  // the truth's visibility judged from. Equal to sensor_pose without pose
  // noise. Ranges and evaluations that must be exact use this one.
  Pose true_sensor_pose;
  // One entry per target, in the scene's target order.
  std::vector<TargetTruth> truth;
  // Aligned with truth: the returns of this scan on each target (the
  // sparsity the paper measures).
  std::vector<int> returns_per_target;
};

// Truth calls a target visible only within the Mid-360's nominal range, 40 m
// at 10 % reflectivity.
inline constexpr double kTruthMaxRangeM = 40.0;

// Renders the lidar's next frame of `scene` and the truth of every target
// (IsTargetVisible beyond the lidar's blind zone and within kTruthMaxRangeM).
// The frame's sensor_pose and true_sensor_pose are both `sensor_pose` with its
// quaternion normalised;
// InvalidArgument when ValidatePose (core/pose.h) rejects it.
absl::StatusOr<SimFrame> RenderFrame(const Scene& scene,
                                     const Pose& sensor_pose, int64_t t_ns,
                                     LidarModel& lidar);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SIM_FRAME_H_

#include "lib/sim/sim_frame.h"

#include <utility>

#include "lib/core/status_macros.h"
#include "lib/sim/visibility.h"

namespace uavtrack::sim {

absl::StatusOr<SimFrame> RenderFrame(const Scene& scene,
                                     const Pose& sensor_pose, int64_t t_ns,
                                     LidarModel& lidar) {
  UAVTRACK_ASSIGN_OR_RETURN(RenderedScan rendered,
                            lidar.Render(scene, sensor_pose, t_ns));
  SimFrame frame;
  frame.scan = std::move(rendered.scan);
  // Render accepted the pose, so this only normalises its quaternion.
  UAVTRACK_ASSIGN_OR_RETURN(frame.sensor_pose, ValidatePose(sensor_pose));
  frame.true_sensor_pose = frame.sensor_pose;
  frame.returns_per_target = std::move(rendered.returns_per_target);
  for (const Target& target : scene.targets()) {
    TargetTruth truth;
    truth.t_ns = t_ns;
    truth.target_id = target.id;
    truth.position = target.position;
    UAVTRACK_ASSIGN_OR_RETURN(
        truth.visible, IsTargetVisible(scene, frame.sensor_pose, target,
                                       lidar.min_range_m(), kTruthMaxRangeM));
    frame.truth.push_back(truth);
  }
  return frame;
}

}  // namespace uavtrack::sim

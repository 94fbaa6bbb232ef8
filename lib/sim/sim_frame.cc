#include "lib/sim/sim_frame.h"

#include <utility>

#include "lib/sim/visibility.h"

namespace uavtrack::sim {

SimFrame RenderFrame(const Scene& scene, const Pose& sensor_pose, int64_t t_ns,
                     LidarModel& lidar) {
  RenderedScan rendered = lidar.Render(scene, sensor_pose, t_ns);
  SimFrame frame;
  frame.scan = std::move(rendered.scan);
  frame.sensor_pose = sensor_pose;
  frame.returns_per_target = std::move(rendered.returns_per_target);
  for (const Target& target : scene.targets()) {
    TargetTruth truth;
    truth.t_ns = t_ns;
    truth.target_id = target.id;
    truth.position = target.position;
    truth.visible =
        IsTargetVisible(scene, sensor_pose, target, kTruthMaxRangeM);
    frame.truth.push_back(truth);
  }
  return frame;
}

}  // namespace uavtrack::sim

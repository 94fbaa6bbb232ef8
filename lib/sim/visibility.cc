#include "lib/sim/visibility.h"

#include "lib/sim/mid360_pattern.h"
#include "lib/sim/shapes.h"

namespace uavtrack::sim {

bool IsTargetVisible(const Scene& scene, const Pose& sensor_pose,
                     const Target& target, double max_range) {
  const Eigen::Vector3d to_target = target.position - sensor_pose.position;
  const double distance = to_target.norm();
  if (distance > max_range) return false;
  if (!InMid360FieldOfView(sensor_pose.orientation.conjugate() * to_target)) {
    return false;
  }
  const Ray sight{sensor_pose.position, to_target / distance};
  return !scene.RayCast(sight, 0.0, distance, target.id).has_value();
}

}  // namespace uavtrack::sim

#include "lib/sim/visibility.h"

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/config/field_checks.h"
#include "lib/core/status_macros.h"
#include "lib/sim/mid360_pattern.h"
#include "lib/sim/shapes.h"

namespace uavtrack::sim {

absl::StatusOr<bool> IsTargetVisible(const Scene& scene,
                                     const Pose& sensor_pose,
                                     const Target& target, double min_range,
                                     double max_range) {
  UAVTRACK_RETURN_IF_ERROR(
      config::CheckAbove("min_range", min_range, 0.0, /*inclusive=*/true));
  UAVTRACK_RETURN_IF_ERROR(config::CheckAbove("max_range", max_range,
                                              min_range, /*inclusive=*/true));
  const absl::StatusOr<Pose> pose = ValidatePose(sensor_pose);
  if (!pose.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("sensor ", pose.status().message()));
  }
  const Eigen::Vector3d to_target = target.position - pose->position;
  const double distance = to_target.norm();
  // Also keeps the direction below finite: distance > min_range >= 0.
  if (distance <= min_range || distance > max_range) return false;
  if (!InMid360FieldOfView(pose->orientation.conjugate() * to_target)) {
    return false;
  }
  const Ray sight{pose->position, to_target / distance};
  return !scene.RayCast(sight, 0.0, distance, target.id).has_value();
}

}  // namespace uavtrack::sim

// Ground-truth visibility: whether a detector could see a target in a scan.
#ifndef UAVTRACK_SIM_VISIBILITY_H_
#define UAVTRACK_SIM_VISIBILITY_H_

#include "absl/status/statusor.h"
#include "lib/core/pose.h"
#include "lib/sim/scene.h"

namespace uavtrack::sim {

// True when the target's centre lies in the Mid-360's field of view from
// `sensor_pose` (L in G: the centre is seen at orientation^-1 * (centre -
// position) in L), farther than `min_range` (the sensor's blind zone, so a
// target at the sensor itself is never visible) and no farther than
// `max_range` from the sensor, and nothing else in the scene (scenery or
// another target) crosses the segment from the sensor to that centre. The
// target's own parts do not block: they are what the sensor would see. The
// observer's airframe is not part of the scene and does not block either: its
// thin legs hide almost nothing, and the detector masks the space around the
// sensor anyway. `target` is one of scene.targets(). InvalidArgument when
// ValidatePose (core/pose.h) rejects the pose, or unless 0 <= min_range <=
// max_range (both finite).
absl::StatusOr<bool> IsTargetVisible(const Scene& scene,
                                     const Pose& sensor_pose,
                                     const Target& target, double min_range,
                                     double max_range);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_VISIBILITY_H_

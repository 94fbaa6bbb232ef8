// Where a target really was at a scan: the reference the metrics compare
// detections and tracks against.
#ifndef UAVTRACK_CORE_GROUND_TRUTH_H_
#define UAVTRACK_CORE_GROUND_TRUTH_H_

#include <cstdint>

#include <Eigen/Core>

namespace uavtrack {

struct TargetTruth {
  int64_t t_ns = 0;       // the scan's time
  int64_t target_id = 0;  // stable identity of the target
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre, global frame G
  // The target is inside the sensor's field of view and range and not
  // occluded: a detector could see it in this scan.
  bool visible = false;
};

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_GROUND_TRUTH_H_

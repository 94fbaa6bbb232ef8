// What one processed scan gives: its detections, and the tracker's
// estimates after the step it took part in. A perception session makes
// these; the wire encodes them, clients and tools read them.
#ifndef UAVTRACK_CORE_PERCEPTION_FRAME_H_
#define UAVTRACK_CORE_PERCEPTION_FRAME_H_

#include <cstdint>
#include <string>
#include <vector>

#include "lib/core/detection.h"
#include "lib/core/pose.h"
#include "lib/core/track_estimate.h"

namespace uavtrack {

struct PerceptionFrame {
  int64_t t_ns = 0;
  std::string sensor_id;
  Pose sensor_pose;  // the scan's ego pose (L in G at t_ns), as it came
  std::vector<Detection> detections;  // this scan's
  // The tracker's estimates after the step at t_ns (all statuses, in
  // increasing track id); scans of several sensors at the same t_ns share
  // one step and these.
  std::vector<TrackEstimate> tracks;
};

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_PERCEPTION_FRAME_H_

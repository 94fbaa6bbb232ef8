// Runs the tracker over a sequence of scans' detections: the loop behind the
// tracking tool, the experiments and the service's equivalence tests, kept
// in one place so that they cannot drift apart.
#ifndef UAVTRACK_EVAL_TRACKER_REPLAY_H_
#define UAVTRACK_EVAL_TRACKER_REPLAY_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/core/detection.h"
#include "lib/core/track_estimate.h"
#include "lib/track/tracker.h"

namespace uavtrack::eval {

struct TrackerReplay {
  // Every step's estimates (all statuses), in step order, by id within a step.
  std::vector<TrackEstimate> tracks;
  track::TrackerStats stats;
};

// One tracker step per scan time (strictly increasing), each with the
// detections of that time. `detections` must be in time order and each
// detection's t_ns a scan time: a scan with no detections is a step with
// none, so misses are counted. InvalidArgument for times out of order or a
// detection at no scan's time; the tracker's own errors name the scan.
absl::StatusOr<TrackerReplay> ReplayTracker(const std::vector<int64_t>& scan_times,
                                            const std::vector<Detection>& detections,
                                            const v1::TrackerConfig& config);

}  // namespace uavtrack::eval

#endif  // UAVTRACK_EVAL_TRACKER_REPLAY_H_

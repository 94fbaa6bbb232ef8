#include "lib/eval/tracker_replay.h"

#include "absl/strings/str_cat.h"
#include "absl/types/span.h"
#include "lib/core/status_macros.h"

namespace uavtrack::eval {

absl::StatusOr<TrackerReplay> ReplayTracker(const std::vector<int64_t>& scan_times,
                                            const std::vector<Detection>& detections,
                                            const v1::TrackerConfig& config) {
  for (size_t i = 1; i < scan_times.size(); ++i) {
    if (scan_times[i] <= scan_times[i - 1]) {
      return absl::InvalidArgumentError(absl::StrCat("scan ", i, ": time ", scan_times[i],
                                                     " ns is not after the previous scan's"));
    }
  }
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<track::Tracker> tracker, track::Tracker::Create(config));
  TrackerReplay replay;
  size_t next = 0;  // first detection not yet given to the tracker
  for (size_t i = 0; i < scan_times.size(); ++i) {
    const int64_t t = scan_times[i];
    if (next < detections.size() && detections[next].t_ns < t) {
      return absl::InvalidArgumentError(absl::StrCat(
          "detection ", next, ": time ", detections[next].t_ns,
          " ns is no scan's time (or the detections are not in time order)"));
    }
    const size_t begin = next;
    while (next < detections.size() && detections[next].t_ns == t) ++next;
    absl::StatusOr<std::vector<TrackEstimate>> step = tracker->Step(
        t, absl::MakeConstSpan(detections.data() + begin, next - begin));
    if (!step.ok()) {
      return absl::Status(step.status().code(),
                          absl::StrCat("scan ", i, " (t_ns ", t, "): ", step.status().message()));
    }
    replay.tracks.insert(replay.tracks.end(), step->begin(), step->end());
  }
  if (next < detections.size()) {
    const bool after_last = scan_times.empty() || detections[next].t_ns > scan_times.back();
    return absl::InvalidArgumentError(absl::StrCat(
        "detection ", next, ": time ", detections[next].t_ns,
        after_last ? " ns is after the last scan's" : " ns is out of time order"));
  }
  replay.stats = tracker->stats();
  return replay;
}

}  // namespace uavtrack::eval

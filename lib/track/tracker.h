// The multi-UAV tracker (paper Sec. III-C): detections of one step in, the
// tracks out. It composes the components of lib/track, each with one job:
//   expire    tracks by time since their last hit (track_lifecycle.h);
//   predict   every live track's IMM filter to the step's time (lib/filter);
//   gate      detections against the predictions (Hypothesiser);
//   associate gated pairs, Hungarian or JPDA (DataAssociator);
//   update    each live track with its weighted detections (ImmUpdate);
//   resurrect dormant tracks with unclaimed detections near their last
//             known position, inside the wider dormant gate (Hungarian),
//             on probation until M of N hits confirm them again;
//   advance   every track's life cycle (track_lifecycle.h);
//   initiate  tracks from the detections still unclaimed (TrackInitiator).
//
// All state lives in the object: trackers are independent and may run in
// parallel threads (one tracker is not safe for concurrent Steps). The same
// configuration and inputs give the same outputs, bit for bit.
#ifndef UAVTRACK_TRACK_TRACKER_H_
#define UAVTRACK_TRACK_TRACKER_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/core/detection.h"
#include "lib/core/track_estimate.h"
#include "lib/track/data_associator.h"
#include "lib/track/hungarian_associator.h"
#include "lib/track/hypothesiser.h"
#include "lib/track/track.h"
#include "lib/track/track_initiator.h"
#include "lib/track/tracker_config.h"

namespace uavtrack::track {

// Counters over a tracker's life; the drops are documented behaviour.
struct TrackerStats {
  int64_t steps = 0;
  int64_t detections = 0;          // received
  int64_t dropped_non_finite = 0;  // detections with a NaN/Inf position
  int64_t dropped_by_track_limit = 0;  // would have started a track past max_tracks
  // Tracks deleted because their filter could not be conditioned (never
  // expected; counted rather than propagated).
  int64_t filter_failures = 0;
  int64_t tracks_started = 0;
  int64_t tracks_confirmed = 0;   // confirmations, re-confirmations after resurrection included
  int64_t resurrections = 0;      // dormant tracks put on probation by a detection
  int64_t tracks_deleted = 0;
  int64_t jpda_approximated_clusters = 0;
  double jpda_max_error_bound = 0.0;
};

class Tracker {
 public:
  // InvalidArgument for an invalid config (ValidateTrackerConfig).
  static absl::StatusOr<std::unique_ptr<Tracker>> Create(const TrackerConfig& config);

  // Advances to t_ns with that step's detections (their position_global;
  // their own t_ns is not used) and returns every live track (tentative,
  // confirmed and dormant) ordered by id. Detections with a non-finite
  // position are dropped and counted. Errors leave the tracker as it was:
  // InvalidArgument when t_ns is earlier than the previous step's (equal
  // times are allowed: two sensors' scans of one instant) or so far from the
  // first step's that nanosecond differences overflow; ResourceExhausted
  // for more than max_detections_per_step detections; Internal if a data
  // associator fails or returns a malformed result (a bug).
  absl::StatusOr<std::vector<TrackEstimate>> Step(int64_t t_ns,
                                                  absl::Span<const Detection> detections);

  const TrackerStats& stats() const { return stats_; }
  const TrackerConfig& config() const { return config_; }

 private:
  explicit Tracker(const TrackerConfig& config);

  TrackEstimate Estimate(const Track& track, int64_t t_ns) const;

  TrackerConfig config_;
  filter::ImmParameters imm_;
  Hypothesiser hypothesiser_;
  std::unique_ptr<DataAssociator> associator_;
  HungarianAssociator resurrector_;
  TrackInitiator initiator_;
  double confident_gate_;

  std::vector<Track> tracks_;  // ordered by id
  int64_t next_id_ = 1;
  bool started_ = false;
  int64_t first_t_ns_ = 0;
  int64_t last_t_ns_ = 0;
  TrackerStats stats_;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_TRACKER_H_

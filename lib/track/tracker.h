// The multi-UAV tracker (paper Sec. III-C): detections of one step in, the
// tracks out. Step composes the components of lib/track, each with one job,
// in these phases (one private function each):
//   expire    tracks by time since their last hit (track_lifecycle.h);
//   predict   every live track's IMM filter to the step's time (lib/filter),
//             and its existence by the survival chain (JIPDA);
//   associate gate detections against the predictions (Hypothesiser), with
//             P_D at each track's range and the clutter density at each
//             detection for JIPDA, associate them (DataAssociator: Hungarian,
//             JPDA, JIPDA or JIPDA*), and update each live track with its
//             weighted detections (ImmUpdate);
//   resurrect dormant tracks with unclaimed detections near their last
//             known position, inside the wider dormant gate (Hungarian),
//             on probation until they are confirmed again;
//   life cycle every track's: M of N and a clock, or existence for JIPDA
//             (track_lifecycle.h);
//   initiate  tracks from the detections still unclaimed (TrackInitiator);
//   commit    the step's tracks and counters, and what JIPDA learns from
//             them: P_D by range (range_detection_probability.h) and the
//             clutter map (clutter_map.h).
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
#include "lib/track/clutter_map.h"
#include "lib/track/hungarian_associator.h"
#include "lib/track/hypothesiser.h"
#include "lib/track/range_detection_probability.h"
#include "lib/track/track.h"
#include "lib/track/track_initiator.h"
#include "lib/track/track_lifecycle.h"
#include "lib/config/tracker_config.h"
#include "uavtrack/v1/session_state.pb.h"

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
  int64_t jipda_unpruned_clusters = 0;  // JIPDA*: clusters solved as JIPDA
  // JPDA: clusters solved with unresolved pairs, and clusters that had
  // pairs but too many joint events, solved as plain JPDA.
  int64_t jpda_unresolved_clusters = 0;
  int64_t jpda_unresolved_too_large = 0;
};

class Tracker {
 public:
  // InvalidArgument for an invalid config (config::ValidateTrackerConfig).
  static absl::StatusOr<std::unique_ptr<Tracker>> Create(const v1::TrackerConfig& config);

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
  const v1::TrackerConfig& config() const { return config_; }
  // What JIPDA has learned (unused, at their priors, for the others).
  const RangeDetectionProbability& detection_probability() const { return detection_probability_; }
  const ClutterMap& clutter_map() const { return clutter_map_; }

  // Everything a Step reads that earlier Steps left (tracks, the next id,
  // the time base, the counters, what JIPDA learned), for a checkpoint
  // (tracker_state.cc). A tracker of the same config restored from it
  // continues bit for bit as this one would.
  void SaveState(v1::TrackerState* state) const;
  // Replaces this tracker's state with `state`; InvalidArgument naming the
  // field when it does not fit this tracker's config (a field of the wrong
  // size, an unknown status, tracks out of id order), the tracker unchanged.
  absl::Status RestoreState(const v1::TrackerState& state);

 private:
  // One step's work, built on copies so that an error leaves the tracker
  // as it was; Commit makes it the tracker's state.
  struct StepWork;

  explicit Tracker(const v1::TrackerConfig& config);

  absl::Status CheckStep(int64_t t_ns, size_t detections) const;
  void Expire(StepWork& work) const;
  void ScreenDetections(StepWork& work) const;
  void Predict(StepWork& work) const;
  absl::Status AssociateAndUpdate(StepWork& work) const;
  void UpdateTrack(int i, const HypothesisTable& table, StepWork& work) const;
  absl::Status ResurrectDormant(StepWork& work) const;
  void AdvanceLifecycles(StepWork& work) const;
  void Initiate(StepWork& work) const;
  void Commit(StepWork& work);
  LifecycleDecision Advance(Track& track, int64_t t_ns) const;

  TrackEstimate Estimate(const Track& track, int64_t t_ns) const;

  v1::TrackerConfig config_;
  filter::ImmParameters imm_;
  Hypothesiser hypothesiser_;
  std::unique_ptr<DataAssociator> associator_;
  HungarianAssociator resurrector_;
  TrackInitiator initiator_;
  double confident_gate_;
  bool by_existence_;  // JIPDA's life cycle and learning
  RangeDetectionProbability detection_probability_;
  ClutterMap clutter_map_;

  std::vector<Track> tracks_;  // ordered by id
  int64_t next_id_ = 1;
  bool started_ = false;
  int64_t first_t_ns_ = 0;
  int64_t last_t_ns_ = 0;
  TrackerStats stats_;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_TRACKER_H_

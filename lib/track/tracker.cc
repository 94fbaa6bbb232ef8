#include "lib/track/tracker.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/core/time.h"
#include "lib/track/imm_parameters.h"
#include "lib/track/track_existence.h"
#include "lib/track/track_lifecycle.h"

namespace uavtrack::track {
namespace {

// Visible existence is kept below 1 (see UpdateTrack).
constexpr double kMaxVisibleExistence = 1.0 - 1e-9;

bool IsFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

// The gated pair (track, detection), or null; table.gated is ordered by
// track, then detection.
const Hypothesis* FindPair(const HypothesisTable& table, int track, int detection) {
  const auto it = std::lower_bound(
      table.gated.begin(), table.gated.end(), std::make_pair(track, detection),
      [](const Hypothesis& h, const std::pair<int, int>& key) {
        return std::make_pair(h.track, h.detection) < key;
      });
  if (it == table.gated.end() || it->track != track || it->detection != detection) return nullptr;
  return &*it;
}

// An associator's result must fit its table: one weight list per track,
// one claim per detection, indices in range, probabilities that can be
// probabilities. Anything else is a bug in the associator (Internal).
absl::Status CheckAssociation(const Association& a, const HypothesisTable& table) {
  if (static_cast<int>(a.track_weights.size()) != table.tracks ||
      static_cast<int>(a.claimed.size()) != table.detections) {
    return absl::InternalError("association does not match its hypothesis table");
  }
  constexpr double kSlack = 1e-9;  // rounding in sums of marginals
  for (const auto& weights : a.track_weights) {
    double total = 0.0;
    for (const DetectionWeight& w : weights) {
      if (w.detection < 0 || w.detection >= table.detections || !(w.probability >= 0.0) ||
          !(w.probability <= 1.0 + kSlack)) {
        return absl::InternalError("association has a weight out of range");
      }
      total += w.probability;
    }
    if (!(total <= 1.0 + kSlack)) return absl::InternalError("association weights sum past 1");
  }
  return absl::OkStatus();
}

// An error of an associator on a table the tracker built is the tracker's
// own fault, not the caller's: Internal.
absl::Status AsInternal(const absl::Status& status) {
  return absl::InternalError(absl::StrCat("data association failed: ", status.message()));
}

}  // namespace

absl::StatusOr<std::unique_ptr<Tracker>> Tracker::Create(const v1::TrackerConfig& config) {
  UAVTRACK_RETURN_IF_ERROR(config::ValidateTrackerConfig(config));
  UAVTRACK_RETURN_IF_ERROR(filter::ValidateImmParameters(ImmParametersFromConfig(config)));
  return std::unique_ptr<Tracker>(new Tracker(config));
}

Tracker::Tracker(const v1::TrackerConfig& config)
    : config_(config),
      imm_(ImmParametersFromConfig(config)),
      hypothesiser_(config),
      associator_(MakeDataAssociator(config)),
      resurrector_(config.hungarian()),
      initiator_(config),
      confident_gate_(config::ChiSquare3Quantile(config.management().confident_gate_probability())),
      by_existence_(config.association() == v1::ASSOCIATION_JIPDA ||
                    config.association() == v1::ASSOCIATION_JIPDA_STAR),
      detection_probability_(config.jipda()),
      clutter_map_(config.jipda()) {}

TrackEstimate Tracker::Estimate(const Track& track, int64_t t_ns) const {
  const filter::GaussianState fused = filter::FuseImm(track.state);
  TrackEstimate e;
  e.track_id = track.id;
  e.status = track.status;
  e.t_ns = t_ns;
  e.position = fused.mean.head<3>();
  e.velocity = fused.mean.tail<3>();
  e.covariance = fused.covariance;
  for (int m = 0; m < filter::kImmModels; ++m) e.model_probabilities[m] = track.state.probabilities(m);
  e.hits = track.hits;
  e.misses = track.misses;
  e.time_since_update_s = SecondsSince(track.last_hit_ns, t_ns);
  return e;
}

struct Tracker::StepWork {
  int64_t t_ns = 0;
  double dt_s = 0.0;
  TrackerStats stats;
  std::vector<Track> tracks;  // the step's tracks, committed at the end
  int64_t next_id = 0;
  absl::Span<const Detection> detections;  // the step's, as given
  // Detections with a finite position; source[j] is z[j]'s index in
  // `detections`.
  std::vector<Eigen::Vector3d> z;
  std::vector<int> source;
  std::vector<char> failed, hit;  // per track
  std::vector<int> live, dormant;  // indices into tracks
  std::vector<filter::ImmPrediction> predictions;  // per live track
  Association association;  // of the live tracks
  std::vector<char> used;   // per detection: claimed or resurrecting
  // JIPDA's learning, applied at commit: the confirmed tracks' steps.
  struct DetectionStep {
    double range, visible, detected;
  };
  std::vector<DetectionStep> detection_steps;

  double range(int j) const { return detections[source[j]].range; }
  // Taken by no live track, yet used: it found a dormant track.
  bool resurrecting(size_t j, double hit_probability) const {
    return used[j] && association.claimed[j] < hit_probability;
  }
};

absl::Status Tracker::CheckStep(int64_t t_ns, size_t detections) const {
  if (started_ && t_ns < last_t_ns_) {
    return absl::InvalidArgumentError(absl::StrCat("step time ", t_ns,
                                                   " ns is before the previous step's ",
                                                   last_t_ns_, " ns"));
  }
  int64_t span_ns = 0;
  if (started_ && __builtin_sub_overflow(t_ns, first_t_ns_, &span_ns)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "step time ", t_ns, " ns is too far from the first step's ", first_t_ns_,
        " ns: time differences would overflow 64-bit nanoseconds"));
  }
  if (static_cast<int64_t>(detections) > config_.max_detections_per_step()) {
    return absl::ResourceExhaustedError(
        absl::StrCat(detections, " detections in one step exceed max_detections_per_step = ",
                     config_.max_detections_per_step()));
  }
  return absl::OkStatus();
}

// Time-based transitions first: after a gap between scans, a track unseen
// for dormant_after, or coasting with too uncertain a prediction, is dormant
// (frozen at its last hit) before it is gated,
// and one unseen for delete_after is gone. A Track is a few kB of fixed-size
// matrices, so moving one is copying it: the list is copied once, compacted
// in place and grown into space reserved for the tracks this step can start.
void Tracker::Expire(StepWork& work) const {
  for (const Track& track : tracks_) {
    work.tracks.push_back(track);
    const LifecycleDecision decision = by_existence_
                                           ? ApplyDormantTimeout(work.tracks.back(), work.t_ns, config_.management())
                                           : ApplyTimeouts(work.tracks.back(), work.t_ns, config_.management());
    if (decision == LifecycleDecision::kDelete) {
      ++work.stats.tracks_deleted;
      work.tracks.pop_back();
    }
  }
}

void Tracker::ScreenDetections(StepWork& work) const {
  const absl::Span<const Detection> detections = work.detections;
  work.z.reserve(detections.size());
  work.source.reserve(detections.size());
  for (size_t k = 0; k < detections.size(); ++k) {
    if (!IsFinite(detections[k].position_global)) {
      ++work.stats.dropped_non_finite;
      continue;
    }
    work.z.push_back(detections[k].position_global);
    work.source.push_back(static_cast<int>(k));
  }
}

void Tracker::Predict(StepWork& work) const {
  work.failed.assign(work.tracks.size(), 0);
  work.hit.assign(work.tracks.size(), 0);
  work.predictions.reserve(work.tracks.size());
  for (size_t k = 0; k < work.tracks.size(); ++k) {
    Track& track = work.tracks[k];
    if (track.status == TrackStatus::kDormant) {
      work.dormant.push_back(static_cast<int>(k));
      continue;
    }
    absl::StatusOr<filter::ImmPrediction> prediction = filter::ImmPredict(track.state, work.dt_s, imm_);
    if (!prediction.ok()) {
      work.failed[k] = 1;
      continue;
    }
    if (by_existence_) track.existence = PredictExistence(track.existence, work.dt_s, config_.jipda());
    work.live.push_back(static_cast<int>(k));
    work.predictions.push_back(*std::move(prediction));
  }
}

absl::Status Tracker::AssociateAndUpdate(StepWork& work) const {
  std::vector<const Track*> live_tracks;
  for (int k : work.live) live_tracks.push_back(&work.tracks[k]);
  HypothesisTable table = hypothesiser_.Gate(work.t_ns, live_tracks, work.predictions, work.z);
  if (by_existence_) {
    for (const Track* track : live_tracks) {
      // Only the visible part can be detected.
      table.existence.push_back(track->existence.visible);
      table.detection_probability.push_back(detection_probability_.At(track->last_range));
    }
    for (const Eigen::Vector3d& z : work.z) table.clutter_density.push_back(clutter_map_.Density(z));
  }
  absl::StatusOr<Association> associated = associator_->Associate(table);
  if (!associated.ok()) return AsInternal(associated.status());
  UAVTRACK_RETURN_IF_ERROR(CheckAssociation(*associated, table));
  if (by_existence_ && associated->existence.size() != work.live.size()) {
    return absl::InternalError("association with existence has no existence per track");
  }
  work.association = *std::move(associated);
  work.stats.jpda_approximated_clusters += work.association.approximated_clusters;
  work.stats.jpda_max_error_bound = std::max(work.stats.jpda_max_error_bound, work.association.error_bound);
  work.stats.jipda_unpruned_clusters += work.association.unpruned_clusters;
  work.stats.jpda_unresolved_clusters += work.association.unresolved_clusters;
  work.stats.jpda_unresolved_too_large += work.association.unresolved_too_large;
  for (size_t i = 0; i < work.live.size(); ++i) UpdateTrack(static_cast<int>(i), table, work);
  return absl::OkStatus();
}

// The i-th live track with its weighted detections: the filter, the hit,
// the anchor, and for JIPDA its existence and what it teaches.
void Tracker::UpdateTrack(int i, const HypothesisTable& table, StepWork& work) const {
  const auto& management = config_.management();
  Track& track = work.tracks[work.live[i]];
  std::vector<filter::WeightedMeasurement> measurements;
  double total = 0.0, best = 0.0;
  int best_detection = -1;
  for (const DetectionWeight& w : work.association.track_weights[i]) {
    measurements.push_back({work.z[w.detection] + w.shift, w.probability});
    total += w.probability;
    if (w.probability > best && !w.unresolved) {
      best = w.probability;
      best_detection = w.detection;
    }
  }
  absl::StatusOr<filter::ImmState> updated = filter::ImmUpdate(work.predictions[i], measurements, imm_);
  if (!updated.ok()) {
    work.failed[work.live[i]] = 1;
    return;
  }
  track.state = *std::move(updated);
  work.hit[work.live[i]] = total >= management.hit_probability();
  if (best_detection >= 0 && best >= management.confident_probability()) {
    const Hypothesis* pair = FindPair(table, i, best_detection);
    if (pair != nullptr && pair->mahalanobis_squared <= confident_gate_) {
      track.anchor_position = work.z[best_detection];
      track.anchor_t_ns = work.t_ns;
    }
  }
  if (!by_existence_) return;
  const Existence& predicted = track.existence;
  // P_D is learned where the target is visible: the step counts for the
  // prior probability of that.
  if (track.status == TrackStatus::kConfirmed && predicted.total() > 0.0) {
    work.detection_steps.push_back({track.last_range, predicted.visible / predicted.total(), total});
  }
  track.existence = UpdateExistence(predicted, work.association.existence[i], total,
                                    table.detection_probability[i], table.gate_probability[i]);
  // Below 1: the table refuses visible existence 1, which would leave a miss
  // no weight.
  track.existence.visible = std::min(track.existence.visible, kMaxVisibleExistence);
  if (work.hit[work.live[i]] && best_detection >= 0) track.last_range = work.range(best_detection);
}

absl::Status Tracker::ResurrectDormant(StepWork& work) const {
  const auto& management = config_.management();
  work.used.assign(work.z.size(), 0);
  std::vector<int> unclaimed;
  for (size_t j = 0; j < work.z.size(); ++j) {
    if (work.association.claimed[j] < management.hit_probability()) {
      unclaimed.push_back(static_cast<int>(j));
    } else {
      work.used[j] = 1;
    }
  }
  if (work.dormant.empty() || unclaimed.empty()) return absl::OkStatus();
  std::vector<const Track*> dormant_tracks;
  for (int k : work.dormant) dormant_tracks.push_back(&work.tracks[k]);
  const HypothesisTable table = hypothesiser_.GateDormant(work.t_ns, dormant_tracks, work.z, unclaimed);
  absl::StatusOr<Association> revived_or = resurrector_.Associate(table);
  if (!revived_or.ok()) return AsInternal(revived_or.status());
  UAVTRACK_RETURN_IF_ERROR(CheckAssociation(*revived_or, table));
  const Association& revived = *revived_or;
  for (size_t i = 0; i < work.dormant.size(); ++i) {
    if (revived.track_weights[i].empty()) continue;
    const int j = unclaimed[revived.track_weights[i].front().detection];
    Track& track = work.tracks[work.dormant[i]];
    Resurrect(track, initiator_.StartState(work.z[j]));
    track.anchor_position = work.z[j];
    track.anchor_t_ns = work.t_ns;
    track.existence = {config_.jipda().resurrection_existence(), 0.0};
    track.last_range = work.range(j);
    work.hit[work.dormant[i]] = 1;
    work.used[j] = 1;
    ++work.stats.resurrections;
  }
  return absl::OkStatus();
}

LifecycleDecision Tracker::Advance(Track& track, int64_t t_ns) const {
  return by_existence_ ? AdvanceLifecycleByExistence(track, t_ns, config_.management(), config_.jipda())
                       : AdvanceLifecycle(track, t_ns, config_.management());
}

// Life cycle; drop the deleted and the failed.
void Tracker::AdvanceLifecycles(StepWork& work) const {
  size_t kept = 0;  // tracks[0, kept) are the survivors so far
  for (size_t k = 0; k < work.tracks.size(); ++k) {
    if (work.failed[k]) {
      ++work.stats.filter_failures;
      ++work.stats.tracks_deleted;
      continue;
    }
    Track& track = work.tracks[k];
    const TrackStatus before = track.status;
    RecordStep(track, work.hit[k], work.t_ns);
    if (Advance(track, work.t_ns) == LifecycleDecision::kDelete) {
      ++work.stats.tracks_deleted;
      continue;
    }
    if (before == TrackStatus::kTentative && track.status == TrackStatus::kConfirmed) {
      ++work.stats.tracks_confirmed;
    }
    if (kept != k) work.tracks[kept] = std::move(track);
    ++kept;
  }
  work.tracks.resize(kept);
}

// Start tracks from what is left.
void Tracker::Initiate(StepWork& work) const {
  std::vector<int> candidates;
  for (size_t j = 0; j < work.z.size(); ++j) {
    if (!work.used[j]) candidates.push_back(work.source[j]);
  }
  std::vector<Eigen::Vector3d> existing;
  existing.reserve(work.tracks.size());
  for (const Track& track : work.tracks) existing.push_back(filter::FuseImm(track.state).mean.head<3>());
  const int capacity = std::max(0, config_.management().max_tracks() - static_cast<int>(work.tracks.size()));
  InitiationResult started = initiator_.Initiate(work.t_ns, work.detections, candidates, existing, capacity, &work.next_id);
  work.stats.dropped_by_track_limit += started.dropped_by_limit;
  for (Track& track : started.tracks) {
    ++work.stats.tracks_started;
    track.existence = {config_.jipda().initial_existence(), 0.0};
    // A one-hit confirmation rule confirms at once.
    if (Advance(track, work.t_ns) == LifecycleDecision::kKeep) {
      if (track.status == TrackStatus::kConfirmed) ++work.stats.tracks_confirmed;
      work.tracks.push_back(std::move(track));
    } else {
      ++work.stats.tracks_deleted;
    }
  }
}

void Tracker::Commit(StepWork& work) {
  tracks_ = std::move(work.tracks);
  stats_ = work.stats;
  next_id_ = work.next_id;
  if (!started_) first_t_ns_ = work.t_ns;
  started_ = true;
  last_t_ns_ = work.t_ns;
  if (!by_existence_) return;
  for (const StepWork::DetectionStep& d : work.detection_steps) {
    detection_probability_.Observe(d.range, d.visible, d.detected);
  }
  // A detection is clutter with the probability that no track took it (the
  // association's joint probabilities, existence included); one that found
  // a dormant track again is not.
  for (size_t j = 0; j < work.z.size(); ++j) {
    if (work.resurrecting(j, config_.management().hit_probability())) continue;
    clutter_map_.Add(work.z[j], 1.0 - std::min(1.0, work.association.claimed[j]));
  }
  clutter_map_.EndStep();
}

absl::StatusOr<std::vector<TrackEstimate>> Tracker::Step(int64_t t_ns, absl::Span<const Detection> detections) {
  UAVTRACK_RETURN_IF_ERROR(CheckStep(t_ns, detections.size()));
  StepWork work;
  work.t_ns = t_ns;
  work.dt_s = started_ ? SecondsSince(last_t_ns_, t_ns) : 0.0;
  work.stats = stats_;
  work.next_id = next_id_;
  work.detections = detections;
  work.tracks.reserve(tracks_.size() + std::min<size_t>(detections.size(),
                                                        static_cast<size_t>(config_.management().max_tracks())));
  Expire(work);
  ++work.stats.steps;
  work.stats.detections += static_cast<int64_t>(detections.size());
  ScreenDetections(work);
  Predict(work);
  UAVTRACK_RETURN_IF_ERROR(AssociateAndUpdate(work));
  UAVTRACK_RETURN_IF_ERROR(ResurrectDormant(work));
  AdvanceLifecycles(work);
  Initiate(work);
  Commit(work);

  std::vector<TrackEstimate> out;
  out.reserve(tracks_.size());
  for (const Track& track : tracks_) out.push_back(Estimate(track, t_ns));
  return out;
}

}  // namespace uavtrack::track

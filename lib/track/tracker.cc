#include "lib/track/tracker.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/track/track_lifecycle.h"

namespace uavtrack::track {
namespace {

constexpr double kNsPerS = 1e9;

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

absl::StatusOr<std::unique_ptr<Tracker>> Tracker::Create(const TrackerConfig& config) {
  UAVTRACK_RETURN_IF_ERROR(ValidateTrackerConfig(config));
  UAVTRACK_RETURN_IF_ERROR(filter::ValidateImmParameters(ImmParametersFromConfig(config)));
  return std::unique_ptr<Tracker>(new Tracker(config));
}

Tracker::Tracker(const TrackerConfig& config)
    : config_(config),
      imm_(ImmParametersFromConfig(config)),
      hypothesiser_(config),
      associator_(MakeDataAssociator(config)),
      resurrector_(config.hungarian()),
      initiator_(config),
      confident_gate_(ChiSquare3Quantile(config.management().confident_gate_probability())) {}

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
  e.time_since_update_s = static_cast<double>(t_ns - track.last_hit_ns) / kNsPerS;
  return e;
}

absl::StatusOr<std::vector<TrackEstimate>> Tracker::Step(int64_t t_ns,
                                                         absl::Span<const Detection> detections) {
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
  if (static_cast<int64_t>(detections.size()) > config_.max_detections_per_step()) {
    return absl::ResourceExhaustedError(
        absl::StrCat(detections.size(), " detections in one step exceed max_detections_per_step = ",
                     config_.max_detections_per_step()));
  }
  const auto& management = config_.management();
  // Work on copies and commit at the end, so that an error leaves the
  // tracker as it was.
  TrackerStats stats = stats_;
  // Time-based transitions first: after a gap between scans, a track unseen
  // for dormant_after is dormant (frozen at its last hit) before it is
  // gated, and one unseen for delete_after is gone.
  // A Track is a few kB of fixed-size matrices, so moving one is copying
  // it: the list is copied once, compacted in place and grown into space
  // reserved here for the tracks this step can start.
  std::vector<Track> next;
  next.reserve(tracks_.size() +
               std::min<size_t>(detections.size(), static_cast<size_t>(management.max_tracks())));
  for (const Track& track : tracks_) {
    next.push_back(track);
    if (ApplyTimeouts(next.back(), t_ns, management) == LifecycleDecision::kDelete) {
      ++stats.tracks_deleted;
      next.pop_back();
    }
  }
  int64_t next_id = next_id_;
  ++stats.steps;
  stats.detections += static_cast<int64_t>(detections.size());

  // Detections with a finite position; `source[j]` is z[j]'s index in
  // `detections`.
  std::vector<Eigen::Vector3d> z;
  std::vector<int> source;
  z.reserve(detections.size());
  source.reserve(detections.size());
  for (size_t k = 0; k < detections.size(); ++k) {
    if (!IsFinite(detections[k].position_global)) {
      ++stats.dropped_non_finite;
      continue;
    }
    z.push_back(detections[k].position_global);
    source.push_back(static_cast<int>(k));
  }
  const double dt_s = started_ ? static_cast<double>(t_ns - last_t_ns_) / kNsPerS : 0.0;

  // Predict every live track.
  std::vector<bool> failed(next.size(), false), hit(next.size(), false);
  std::vector<int> live, dormant;
  std::vector<filter::ImmPrediction> predictions;
  predictions.reserve(next.size());
  for (size_t k = 0; k < next.size(); ++k) {
    if (next[k].status == TrackStatus::kDormant) {
      dormant.push_back(static_cast<int>(k));
      continue;
    }
    absl::StatusOr<filter::ImmPrediction> prediction = filter::ImmPredict(next[k].state, dt_s, imm_);
    if (!prediction.ok()) {
      failed[k] = true;
      continue;
    }
    live.push_back(static_cast<int>(k));
    predictions.push_back(*std::move(prediction));
  }

  // Gate, associate, update.
  std::vector<const Track*> live_tracks;
  for (int k : live) live_tracks.push_back(&next[k]);
  const HypothesisTable table = hypothesiser_.Gate(t_ns, live_tracks, predictions, z);
  absl::StatusOr<Association> associated = associator_->Associate(table);
  if (!associated.ok()) return AsInternal(associated.status());
  UAVTRACK_RETURN_IF_ERROR(CheckAssociation(*associated, table));
  const Association& association = *associated;
  stats.jpda_approximated_clusters += association.approximated_clusters;
  stats.jpda_max_error_bound = std::max(stats.jpda_max_error_bound, association.error_bound);
  for (size_t i = 0; i < live.size(); ++i) {
    Track& track = next[live[i]];
    std::vector<filter::WeightedMeasurement> measurements;
    double total = 0.0, best = 0.0;
    int best_detection = -1;
    for (const DetectionWeight& w : association.track_weights[i]) {
      measurements.push_back({z[w.detection], w.probability});
      total += w.probability;
      if (w.probability > best) {
        best = w.probability;
        best_detection = w.detection;
      }
    }
    absl::StatusOr<filter::ImmState> updated = filter::ImmUpdate(predictions[i], measurements, imm_);
    if (!updated.ok()) {
      failed[live[i]] = true;
      continue;
    }
    track.state = *std::move(updated);
    hit[live[i]] = total >= management.hit_probability();
    if (best_detection >= 0 && best >= management.confident_probability()) {
      const Hypothesis* pair = FindPair(table, static_cast<int>(i), best_detection);
      if (pair != nullptr && pair->mahalanobis_squared <= confident_gate_) {
        track.anchor_position = z[best_detection];
        track.anchor_t_ns = t_ns;
      }
    }
  }

  // Resurrect dormant tracks with the detections no live track claimed.
  std::vector<bool> used(z.size(), false);
  std::vector<int> unclaimed;
  for (size_t j = 0; j < z.size(); ++j) {
    if (association.claimed[j] < management.hit_probability()) unclaimed.push_back(static_cast<int>(j));
    else used[j] = true;
  }
  if (!dormant.empty() && !unclaimed.empty()) {
    std::vector<const Track*> dormant_tracks;
    for (int k : dormant) dormant_tracks.push_back(&next[k]);
    const HypothesisTable dormant_table =
        hypothesiser_.GateDormant(t_ns, dormant_tracks, z, unclaimed);
    absl::StatusOr<Association> revived_or = resurrector_.Associate(dormant_table);
    if (!revived_or.ok()) return AsInternal(revived_or.status());
    UAVTRACK_RETURN_IF_ERROR(CheckAssociation(*revived_or, dormant_table));
    const Association& revived = *revived_or;
    for (size_t i = 0; i < dormant.size(); ++i) {
      if (revived.track_weights[i].empty()) continue;
      const int j = unclaimed[revived.track_weights[i].front().detection];
      Track& track = next[dormant[i]];
      Resurrect(track, initiator_.StartState(z[j]));
      track.anchor_position = z[j];
      track.anchor_t_ns = t_ns;
      hit[dormant[i]] = true;
      used[j] = true;
      ++stats.resurrections;
    }
  }

  // Life cycle; drop the deleted and the failed.
  size_t kept = 0;  // next[0, kept) are the survivors so far
  for (size_t k = 0; k < next.size(); ++k) {
    if (failed[k]) {
      ++stats.filter_failures;
      ++stats.tracks_deleted;
      continue;
    }
    Track& track = next[k];
    const TrackStatus before = track.status;
    RecordStep(track, hit[k], t_ns);
    if (AdvanceLifecycle(track, t_ns, management) == LifecycleDecision::kDelete) {
      ++stats.tracks_deleted;
      continue;
    }
    if (before == TrackStatus::kTentative && track.status == TrackStatus::kConfirmed) {
      ++stats.tracks_confirmed;
    }
    if (kept != k) next[kept] = std::move(track);
    ++kept;
  }
  next.resize(kept);

  // Start tracks from what is left.
  std::vector<int> candidates;
  for (size_t j = 0; j < z.size(); ++j) {
    if (!used[j]) candidates.push_back(source[j]);
  }
  std::vector<Eigen::Vector3d> existing;
  existing.reserve(next.size());
  for (const Track& track : next) {
    existing.push_back(filter::FuseImm(track.state).mean.head<3>());
  }
  const int capacity = std::max(0, management.max_tracks() - static_cast<int>(next.size()));
  InitiationResult started =
      initiator_.Initiate(t_ns, detections, candidates, existing, capacity, &next_id);
  stats.dropped_by_track_limit += started.dropped_by_limit;
  for (Track& track : started.tracks) {
    ++stats.tracks_started;
    // A one-hit confirmation rule confirms at once.
    if (AdvanceLifecycle(track, t_ns, management) == LifecycleDecision::kKeep) {
      if (track.status == TrackStatus::kConfirmed) ++stats.tracks_confirmed;
      next.push_back(std::move(track));
    } else {
      ++stats.tracks_deleted;
    }
  }

  // Commit.
  tracks_ = std::move(next);
  stats_ = stats;
  next_id_ = next_id;
  if (!started_) first_t_ns_ = t_ns;
  started_ = true;
  last_t_ns_ = t_ns;

  std::vector<TrackEstimate> out;
  out.reserve(tracks_.size());
  for (const Track& track : tracks_) out.push_back(Estimate(track, t_ns));
  return out;
}

}  // namespace uavtrack::track

// The tracker's state to and from its checkpoint message
// (proto/uavtrack/v1/session_state.proto, TrackerState): the tracks with
// their IMM filters, the id counter, the time base, the counters, and what
// JIPDA learned (P_D by range, the clutter map).
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "lib/core/state_fields.h"
#include "lib/core/status_macros.h"
#include "lib/track/clutter_map.h"
#include "lib/track/range_detection_probability.h"
#include "lib/track/tracker.h"

namespace uavtrack::track {
namespace {

void SaveImm(const filter::ImmState& imm, v1::ImmStateProto* out) {
  for (const filter::GaussianState& model : imm.models) {
    v1::GaussianStateProto* m = out->add_models();
    AppendCoefficients(model.mean, m->mutable_mean());
    AppendCoefficients(model.covariance, m->mutable_covariance());
  }
  AppendCoefficients(imm.probabilities, out->mutable_probabilities());
}

absl::Status RestoreImm(const v1::ImmStateProto& in, absl::string_view name, filter::ImmState* imm) {
  if (in.models_size() != filter::kImmModels) {
    return absl::InvalidArgumentError(
        absl::StrCat("state field ", name, ".models has ", in.models_size(), " models, not ", filter::kImmModels));
  }
  for (int m = 0; m < filter::kImmModels; ++m) {
    UAVTRACK_RETURN_IF_ERROR(ReadCoefficients(in.models(m).mean(), absl::StrCat(name, ".mean"), &imm->models[m].mean));
    UAVTRACK_RETURN_IF_ERROR(
        ReadCoefficients(in.models(m).covariance(), absl::StrCat(name, ".covariance"), &imm->models[m].covariance));
  }
  return ReadCoefficients(in.probabilities(), absl::StrCat(name, ".probabilities"), &imm->probabilities);
}

void SaveTrack(const Track& track, v1::TrackState* out) {
  out->set_id(track.id);
  out->set_status(static_cast<int>(track.status));
  SaveImm(track.state, out->mutable_state());
  SaveImm(track.last_hit_state, out->mutable_last_hit_state());
  out->set_created_ns(track.created_ns);
  out->set_last_hit_ns(track.last_hit_ns);
  out->set_steps(track.steps);
  out->set_hits(track.hits);
  out->set_misses(track.misses);
  out->set_window_steps(track.window_steps);
  out->set_window_hits(track.window_hits);
  out->set_on_probation(track.on_probation);
  SaveImm(track.dormant_state, out->mutable_dormant_state());
  out->set_dormant_last_hit_ns(track.dormant_last_hit_ns);
  out->set_existence_visible(track.existence.visible);
  out->set_existence_hidden(track.existence.hidden);
  out->set_last_range(track.last_range);
  AppendCoefficients(track.anchor_position, out->mutable_anchor_position());
  out->set_anchor_t_ns(track.anchor_t_ns);
}

absl::StatusOr<Track> RestoreTrack(const v1::TrackState& in) {
  Track track;
  track.id = in.id();
  if (in.status() < static_cast<int>(TrackStatus::kTentative) ||
      in.status() > static_cast<int>(TrackStatus::kDormant)) {
    return absl::InvalidArgumentError(absl::StrCat("track ", in.id(), ": status ", in.status(), " is not a status"));
  }
  track.status = static_cast<TrackStatus>(in.status());
  UAVTRACK_RETURN_IF_ERROR(RestoreImm(in.state(), "track.state", &track.state));
  UAVTRACK_RETURN_IF_ERROR(RestoreImm(in.last_hit_state(), "track.last_hit_state", &track.last_hit_state));
  track.created_ns = in.created_ns();
  track.last_hit_ns = in.last_hit_ns();
  track.steps = in.steps();
  track.hits = in.hits();
  track.misses = in.misses();
  track.window_steps = in.window_steps();
  track.window_hits = in.window_hits();
  track.on_probation = in.on_probation();
  UAVTRACK_RETURN_IF_ERROR(RestoreImm(in.dormant_state(), "track.dormant_state", &track.dormant_state));
  track.dormant_last_hit_ns = in.dormant_last_hit_ns();
  track.existence = {in.existence_visible(), in.existence_hidden()};
  track.last_range = in.last_range();
  UAVTRACK_RETURN_IF_ERROR(ReadCoefficients(in.anchor_position(), "track.anchor_position", &track.anchor_position));
  track.anchor_t_ns = in.anchor_t_ns();
  return track;
}

void SaveStats(const TrackerStats& s, v1::TrackerStatsState* out) {
  out->set_steps(s.steps);
  out->set_detections(s.detections);
  out->set_dropped_non_finite(s.dropped_non_finite);
  out->set_dropped_by_track_limit(s.dropped_by_track_limit);
  out->set_filter_failures(s.filter_failures);
  out->set_tracks_started(s.tracks_started);
  out->set_tracks_confirmed(s.tracks_confirmed);
  out->set_resurrections(s.resurrections);
  out->set_tracks_deleted(s.tracks_deleted);
  out->set_jpda_approximated_clusters(s.jpda_approximated_clusters);
  out->set_jpda_max_error_bound(s.jpda_max_error_bound);
  out->set_jipda_unpruned_clusters(s.jipda_unpruned_clusters);
  out->set_jpda_unresolved_clusters(s.jpda_unresolved_clusters);
  out->set_jpda_unresolved_too_large(s.jpda_unresolved_too_large);
}

TrackerStats RestoreStats(const v1::TrackerStatsState& in) {
  TrackerStats s;
  s.steps = in.steps();
  s.detections = in.detections();
  s.dropped_non_finite = in.dropped_non_finite();
  s.dropped_by_track_limit = in.dropped_by_track_limit();
  s.filter_failures = in.filter_failures();
  s.tracks_started = in.tracks_started();
  s.tracks_confirmed = in.tracks_confirmed();
  s.resurrections = in.resurrections();
  s.tracks_deleted = in.tracks_deleted();
  s.jpda_approximated_clusters = in.jpda_approximated_clusters();
  s.jpda_max_error_bound = in.jpda_max_error_bound();
  s.jipda_unpruned_clusters = in.jipda_unpruned_clusters();
  s.jpda_unresolved_clusters = in.jpda_unresolved_clusters();
  s.jpda_unresolved_too_large = in.jpda_unresolved_too_large();
  return s;
}

}  // namespace

void ClutterMap::SaveState(v1::TrackerState* state) const {
  for (const Cell& cell : cells_) {
    v1::ClutterCellState* c = state->add_clutter_cells();
    c->set_key(cell.key);
    c->set_count(cell.count);
    c->set_last_step(cell.last_step);
    c->set_rank(cell.rank);
  }
  state->set_clutter_steps(steps_);
}

absl::Status ClutterMap::RestoreState(const v1::TrackerState& state) {
  if (state.clutter_cells_size() > config_.max_clutter_cells()) {
    return absl::InvalidArgumentError(
        absl::StrCat("state has ", state.clutter_cells_size(),
                     " clutter cells, more than max_clutter_cells = ", config_.max_clutter_cells()));
  }
  std::vector<Cell> cells;
  absl::flat_hash_map<int64_t, int> slot_of;
  for (const v1::ClutterCellState& c : state.clutter_cells()) {
    if (!slot_of.emplace(c.key(), static_cast<int>(cells.size())).second) {
      return absl::InvalidArgumentError(absl::StrCat("state has clutter cell ", c.key(), " twice"));
    }
    cells.push_back(Cell{c.key(), c.count(), c.last_step(), c.rank()});
  }
  cells.reserve(static_cast<size_t>(config_.max_clutter_cells()));
  cells_ = std::move(cells);
  slot_of_ = std::move(slot_of);
  steps_ = state.clutter_steps();
  return absl::OkStatus();
}

void RangeDetectionProbability::SaveState(v1::TrackerState* state) const {
  for (double v : opportunities_) state->add_detection_opportunities(v);
  for (double v : detections_) state->add_detection_detections(v);
}

absl::Status RangeDetectionProbability::RestoreState(const v1::TrackerState& state) {
  if (state.detection_opportunities_size() != bins() || state.detection_detections_size() != bins()) {
    return absl::InvalidArgumentError(absl::StrCat("state has ", state.detection_opportunities_size(), " and ",
                                                   state.detection_detections_size(),
                                                   " detection-probability bins; the config gives ", bins()));
  }
  opportunities_.assign(state.detection_opportunities().begin(), state.detection_opportunities().end());
  detections_.assign(state.detection_detections().begin(), state.detection_detections().end());
  return absl::OkStatus();
}

void Tracker::SaveState(v1::TrackerState* state) const {
  state->Clear();
  for (const Track& track : tracks_) SaveTrack(track, state->add_tracks());
  state->set_next_id(next_id_);
  state->set_started(started_);
  state->set_first_t_ns(first_t_ns_);
  state->set_last_t_ns(last_t_ns_);
  SaveStats(stats_, state->mutable_stats());
  detection_probability_.SaveState(state);
  clutter_map_.SaveState(state);
}

absl::Status Tracker::RestoreState(const v1::TrackerState& state) {
  std::vector<Track> tracks;
  for (const v1::TrackState& t : state.tracks()) {
    UAVTRACK_ASSIGN_OR_RETURN(Track track, RestoreTrack(t));
    if (!tracks.empty() && track.id <= tracks.back().id) {
      return absl::InvalidArgumentError(absl::StrCat("state's track ", track.id, " is out of id order"));
    }
    if (track.id >= state.next_id()) {
      return absl::InvalidArgumentError(
          absl::StrCat("state's track ", track.id, " is not below its next_id ", state.next_id()));
    }
    tracks.push_back(std::move(track));
  }
  // Both learners are checked before either changes, so that an error
  // leaves the tracker as it was.
  RangeDetectionProbability detection_probability = detection_probability_;
  ClutterMap clutter_map = clutter_map_;
  UAVTRACK_RETURN_IF_ERROR(detection_probability.RestoreState(state));
  UAVTRACK_RETURN_IF_ERROR(clutter_map.RestoreState(state));
  tracks_ = std::move(tracks);
  next_id_ = state.next_id();
  started_ = state.started();
  first_t_ns_ = state.first_t_ns();
  last_t_ns_ = state.last_t_ns();
  stats_ = RestoreStats(state.stats());
  detection_probability_ = std::move(detection_probability);
  clutter_map_ = std::move(clutter_map);
  return absl::OkStatus();
}

}  // namespace uavtrack::track

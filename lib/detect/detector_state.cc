// A detector's state to and from its checkpoint message
// (proto/uavtrack/v1/session_state.proto, DetectorState): Layers 2 and 3's
// candidate history, the scan times, the recent range images and the
// static-scene map with its floor (docs/static_scene_model.md).
#include <algorithm>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "lib/core/state_fields.h"
#include "lib/core/status_macros.h"
#include "lib/detect/cell_gaussian.h"
#include "lib/detect/detector.h"
#include "lib/detect/floor_map.h"
#include "lib/detect/range_image.h"
#include "lib/detect/static_scene_map.h"

namespace uavtrack::detect {

void CellGaussian::SaveState(v1::SceneCellState* state) const {
  state->set_weight(weight_);
  AppendCoefficients(mean_, state->mutable_mean());
  AppendCoefficients(scatter_, state->mutable_scatter());
  AppendCoefficients(covariance_, state->mutable_covariance());
  AppendCoefficients(information_, state->mutable_information());
  AppendCoefficients(thin_axis_, state->mutable_thin_axis());
  state->set_surface(surface_);
  state->set_pending(pending_);
}

absl::Status CellGaussian::RestoreState(const v1::SceneCellState& state) {
  CellGaussian g;
  g.weight_ = state.weight();
  UAVTRACK_RETURN_IF_ERROR(ReadCoefficients(state.mean(), "cell.mean", &g.mean_));
  UAVTRACK_RETURN_IF_ERROR(ReadCoefficients(state.scatter(), "cell.scatter", &g.scatter_));
  UAVTRACK_RETURN_IF_ERROR(ReadCoefficients(state.covariance(), "cell.covariance", &g.covariance_));
  UAVTRACK_RETURN_IF_ERROR(ReadCoefficients(state.information(), "cell.information", &g.information_));
  UAVTRACK_RETURN_IF_ERROR(ReadCoefficients(state.thin_axis(), "cell.thin_axis", &g.thin_axis_));
  g.surface_ = state.surface();
  g.pending_ = state.pending();
  *this = g;
  return absl::OkStatus();
}

void FloorMap::SaveState(v1::StaticSceneMapState* state) const {
  // By key: the hash map's order differs between processes.
  std::vector<std::pair<uint64_t, float>> columns(lowest_.begin(), lowest_.end());
  std::sort(columns.begin(), columns.end());
  for (const auto& [key, lowest] : columns) {
    v1::FloorColumnState* c = state->add_floor();
    c->set_key(key);
    c->set_lowest(lowest);
  }
}

void FloorMap::RestoreState(const v1::StaticSceneMapState& state) {
  lowest_.clear();
  for (const v1::FloorColumnState& c : state.floor()) lowest_[c.key()] = c.lowest();
}

void RangeImage::SaveState(v1::RangeImageState* state) const {
  AppendCoefficients(origin_, state->mutable_origin());
  state->mutable_nearest()->Add(nearest_.begin(), nearest_.end());
  state->set_returns(returns_);
}

absl::Status RangeImage::RestoreState(const v1::RangeImageState& state) {
  if (state.nearest_size() != kBins) {
    return absl::InvalidArgumentError(
        absl::StrCat("state's range image has ", state.nearest_size(), " bins, not ", kBins));
  }
  Eigen::Vector3d origin;
  UAVTRACK_RETURN_IF_ERROR(ReadCoefficients(state.origin(), "range_image.origin", &origin));
  origin_ = origin;
  nearest_.assign(state.nearest().begin(), state.nearest().end());
  returns_ = state.returns();
  return absl::OkStatus();
}

void StaticSceneMap::SaveState(v1::StaticSceneMapState* state) const {
  state->set_has_origin(origin_.has_value());
  if (origin_) AppendCoefficients(*origin_, state->mutable_origin());
  for (const Cell& cell : cells_) {
    v1::SceneCellState* c = state->add_cells();
    c->set_key(cell.key);
    c->set_last_hit_ns(cell.last_hit_ns);
    c->set_last_seen_ns(cell.last_seen_ns);
    c->mutable_hits()->set_bits(cell.hits.bits());
    c->mutable_hits()->set_slot(cell.hits.slot());
    c->mutable_seen()->set_bits(cell.seen.bits());
    c->mutable_seen()->set_slot(cell.seen.slot());
    c->set_free_checks(cell.free_checks);
    c->set_state(static_cast<uint32_t>(cell.state));
    cell.shape.SaveState(c);
  }
  floor_.SaveState(state);
  state->set_cursor(cursor_);
  state->set_refused(refused_);
  state->set_freed(freed_);
}

absl::Status StaticSceneMap::RestoreState(const v1::StaticSceneMapState& state) {
  if (state.cells_size() > config_.max_cells()) {
    return absl::InvalidArgumentError(absl::StrCat("state's static-scene map has ", state.cells_size(),
                                                   " cells, more than max_cells = ", config_.max_cells()));
  }
  std::optional<Eigen::Vector3d> origin;
  if (state.has_origin()) {
    origin.emplace();
    UAVTRACK_RETURN_IF_ERROR(ReadCoefficients(state.origin(), "static_map.origin", &*origin));
  }
  std::vector<Cell> cells(static_cast<size_t>(state.cells_size()));
  absl::flat_hash_map<uint64_t, uint32_t> index;
  for (int i = 0; i < state.cells_size(); ++i) {
    const v1::SceneCellState& c = state.cells(i);
    if (!index.emplace(c.key(), static_cast<uint32_t>(i)).second) {
      return absl::InvalidArgumentError(absl::StrCat("state's static-scene map has cell key ", c.key(), " twice"));
    }
    if (c.free_checks() > 255 || c.state() > static_cast<uint32_t>(State::kStatic)) {
      return absl::InvalidArgumentError(absl::StrCat("state's static-scene cell ", c.key(), " has free_checks ",
                                                     c.free_checks(), ", state ", c.state(), ": out of range"));
    }
    Cell& cell = cells[i];
    cell.key = c.key();
    cell.last_hit_ns = c.last_hit_ns();
    cell.last_seen_ns = c.last_seen_ns();
    cell.hits = SlotWindow(c.hits().bits(), c.hits().slot());
    cell.seen = SlotWindow(c.seen().bits(), c.seen().slot());
    cell.free_checks = static_cast<uint8_t>(c.free_checks());
    cell.state = static_cast<State>(c.state());
    UAVTRACK_RETURN_IF_ERROR(cell.shape.RestoreState(c));
  }
  if (state.cursor() > cells.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("state's static-scene map cursor ", state.cursor(), " is past its ", cells.size(), " cells"));
  }
  origin_ = origin;
  cells_ = std::move(cells);
  index_ = std::move(index);
  floor_.RestoreState(state);
  cursor_ = static_cast<size_t>(state.cursor());
  refused_ = state.refused();
  freed_ = state.freed();
  return absl::OkStatus();
}

void Detector::SaveState(v1::DetectorState* state) const {
  state->Clear();
  for (int i = 0; i < history_.size(); ++i) {
    const ScanCandidates& scan = history_.ago(i);
    v1::ScanCandidatesState* s = state->add_history();
    s->set_t_ns(scan.t_ns);
    for (const Eigen::Vector3d& p : scan.positions) AppendCoefficients(p, s->mutable_positions());
  }
  if (last_t_ns_) state->set_last_t_ns(*last_t_ns_);
  if (first_t_ns_) state->set_first_t_ns(*first_t_ns_);
  if (map_) map_->SaveState(state->mutable_static_map());
  for (int i = images_.kept() - 1; i >= 0; --i) images_.ago(i).SaveState(state->add_images());
}

absl::Status Detector::RestoreState(const v1::DetectorState& state) {
  if (state.history_size() > std::max(1, config_.consistency().k())) {
    return absl::InvalidArgumentError(
        absl::StrCat("detector state has ", state.history_size(), " scans of history, more than consistency.k allows"));
  }
  if (state.images_size() > images_.capacity()) {
    return absl::InvalidArgumentError(absl::StrCat("detector state has ", state.images_size(),
                                                   " range images, more than the config keeps (", images_.capacity(),
                                                   ")"));
  }
  if (!map_ && state.static_map().cells_size() > 0) {
    return absl::InvalidArgumentError("detector state has a static-scene map; the config disables it");
  }
  // Built aside and moved in, so that an error leaves the detector as it was.
  CandidateHistory history(std::max(1, config_.consistency().k()));
  for (int i = state.history_size() - 1; i >= 0; --i) {  // oldest first
    const v1::ScanCandidatesState& s = state.history(i);
    if (s.positions_size() % 3 != 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("detector state's history at t_ns ", s.t_ns(), " has ", s.positions_size(), " coordinates"));
    }
    ScanCandidates scan{s.t_ns(), {}};
    for (int k = 0; k < s.positions_size(); k += 3) {
      scan.positions.emplace_back(s.positions(k), s.positions(k + 1), s.positions(k + 2));
    }
    history.Push(std::move(scan));
  }
  RangeImageHistory images(images_.capacity());
  for (const v1::RangeImageState& image : state.images()) {
    UAVTRACK_RETURN_IF_ERROR(images.StartScan().RestoreState(image));
  }
  std::optional<StaticSceneMap> map = map_;
  if (map) UAVTRACK_RETURN_IF_ERROR(map->RestoreState(state.static_map()));
  history_ = std::move(history);
  images_ = std::move(images);
  map_ = std::move(map);
  last_t_ns_ = state.has_last_t_ns() ? std::optional<int64_t>(state.last_t_ns()) : std::nullopt;
  first_t_ns_ = state.has_first_t_ns() ? std::optional<int64_t>(state.first_t_ns()) : std::nullopt;
  return absl::OkStatus();
}

}  // namespace uavtrack::detect

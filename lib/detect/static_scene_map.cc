#include "lib/detect/static_scene_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace uavtrack::detect {
namespace {

// Keys pack three cell coordinates of 21 bits each, offset so that they are
// never negative: +-2^20 cells about the origin (1,049 km at 1 m).
constexpr int kKeyBits = 21;
constexpr int64_t kKeyOffset = int64_t{1} << (kKeyBits - 1);
constexpr uint64_t kKeyMask = (uint64_t{1} << kKeyBits) - 1;
// One cell short of the key range, so that every neighbour has a key too.
constexpr int64_t kKeyLimit = kKeyOffset - 2;

// Returns a cell needs before its covariance is taken as its shape.
constexpr float kShapeWeight = 5.0f;
// What a level surface needs to count as floor: returns, and a two-sigma
// width along its plane, the narrower way (a 1 m cell filled evenly: 0.58 m).
constexpr float kFloorWeight = 10.0f;
constexpr float kFloorWidth = 0.3f;

uint64_t Pack(const Eigen::Array3i& c) {
  return (static_cast<uint64_t>(c.x() + kKeyOffset) << (2 * kKeyBits)) |
         (static_cast<uint64_t>(c.y() + kKeyOffset) << kKeyBits) | static_cast<uint64_t>(c.z() + kKeyOffset);
}

Eigen::Array3i Unpack(uint64_t key) {
  const auto axis = [key](int shift) {
    return static_cast<int>(static_cast<int64_t>((key >> shift) & kKeyMask) - kKeyOffset);
  };
  return Eigen::Array3i(axis(2 * kKeyBits), axis(kKeyBits), axis(0));
}

// The n-th of the 27 cells around (and including, n = 13) `key`.
uint64_t NeighbourOf(uint64_t key, int n) {
  return Pack(Unpack(key) + Eigen::Array3i(n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1));
}

int64_t Nanoseconds(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

}  // namespace

StaticSceneMap::StaticSceneMap(const v1::StaticMapConfig& config, double r_max)
    : config_(config),
      keep_radius_(r_max + config.keep_margin()),
      inverse_cell_(1.0 / config.cell_size()) {
  shape_options_.floor_variance = static_cast<float>(config.sigma_floor() * config.sigma_floor());
  shape_options_.surface_variance = static_cast<float>(config.surface_sigma() * config.surface_sigma());
}

std::optional<uint64_t> StaticSceneMap::KeyOf(const Eigen::Vector3d& p) const {
  if (!origin_) return std::nullopt;
  const Eigen::Vector3d scaled = (p - *origin_) * inverse_cell_;
  Eigen::Array3i c;
  for (int a = 0; a < 3; ++a) {
    const double v = std::floor(scaled[a]);
    if (!(std::abs(v) < static_cast<double>(kKeyLimit))) return std::nullopt;  // NaN too
    c[a] = static_cast<int>(v);
  }
  return Pack(c);
}

Eigen::Vector3d StaticSceneMap::CornerOf(uint64_t key) const {
  return *origin_ + Unpack(key).cast<double>().matrix() * config_.cell_size();
}

Eigen::Vector3f StaticSceneMap::Local(const Cell& cell, const Eigen::Vector3d& p) const {
  return (p - CornerOf(cell.key)).cast<float>();
}

Eigen::Vector3d StaticSceneMap::MeanOf(const Cell& cell) const {
  return CornerOf(cell.key) + cell.shape.mean().cast<double>();
}

const StaticSceneMap::Cell* StaticSceneMap::Find(uint64_t key) const {
  const auto it = index_.find(key);
  return it == index_.end() ? nullptr : &cells_[it->second];
}

const StaticSceneMap::Cell* StaticSceneMap::Find(uint64_t key, uint32_t hint) const {
  if (hint < cells_.size() && cells_[hint].key == key) return &cells_[hint];
  return Find(key);
}

void StaticSceneMap::Locate(ScanReturns& returns) const {
  const size_t n = returns.points.size();
  returns.keys.assign(n, kNoKey);
  returns.cells.assign(n, kNoCell);
  for (size_t i = 0; i < n; ++i) {
    const std::optional<uint64_t> key = KeyOf(returns.points[i]);
    if (key) returns.keys[i] = *key;
  }
  // The keys first, then the lookups with the index's slots for the key
  // kPrefetchAhead returns on requested in advance: successive returns fall
  // in unrelated cells, so a lookup not requested early waits for memory
  // (bench/README.md has the figures).
  constexpr size_t kPrefetchAhead = 8;
  for (size_t i = 0; i < n; ++i) {
    if (i + kPrefetchAhead < n && returns.keys[i + kPrefetchAhead] != kNoKey) {
      index_.prefetch(returns.keys[i + kPrefetchAhead]);
    }
    if (returns.keys[i] == kNoKey) continue;
    const auto it = index_.find(returns.keys[i]);
    if (it != index_.end()) returns.cells[i] = it->second;
  }
}

bool StaticSceneMap::Explains(const Eigen::Vector3d& p) const {
  const std::optional<uint64_t> key = KeyOf(p);
  return key && ExplainsAt(p, *key, Find(*key));
}

bool StaticSceneMap::Explains(const ScanReturns& returns, size_t i) const {
  const uint64_t key = returns.keys[i];
  return key != kNoKey && ExplainsAt(returns.points[i], key, Find(key, returns.cells[i]));
}

bool StaticSceneMap::ExplainsAt(const Eigen::Vector3d& p, uint64_t key, const Cell* own_cell) const {
  const float explain2 = static_cast<float>(config_.explain_sigmas() * config_.explain_sigmas());
  const auto explains = [&](const Cell* cell) {
    return cell != nullptr && cell->state == State::kStatic && cell->shape.Distance2(Local(*cell, p)) <= explain2;
  };
  if (explains(own_cell)) return true;
  // The structure that can explain p lies in its own cell or, when p is
  // near a face, edge or corner, in the cells across it: the seven cells
  // towards the nearest corner cover every such case.
  const Eigen::Array3i own = Unpack(key);
  const Eigen::Vector3d local = (p - CornerOf(key)) * inverse_cell_;
  const Eigen::Array3i toward(local.x() < 0.5 ? -1 : 1, local.y() < 0.5 ? -1 : 1, local.z() < 0.5 ? -1 : 1);
  for (int corner = 1; corner < 8; ++corner) {
    const Eigen::Array3i step((corner & 1) ? toward.x() : 0, (corner & 2) ? toward.y() : 0,
                              (corner & 4) ? toward.z() : 0);
    if (explains(Find(Pack(own + step)))) return true;
  }
  return false;
}

bool StaticSceneMap::NearFloor(const Eigen::Vector3d& p, double depth) const {
  if (!(depth > 0.0) || !p.allFinite()) return false;
  const std::optional<double> floor = floor_.FloorUnder(p);
  // A metre of the floor's depth below it too: ground returns that pose
  // error carries under the learned ground. Farther below, the floor is a
  // roof and the ground under it was never seen.
  return floor && p.z() >= *floor - 1.0 && p.z() - *floor < depth;
}

StaticSceneMap::Cell* StaticSceneMap::Seen(uint64_t key, uint32_t hint, int64_t t_ns) {
  if (hint < cells_.size() && cells_[hint].key == key) {
    Cell& c = cells_[hint];
    c.seen.Mark(SlotWindow::SlotOf(t_ns));
    c.last_seen_ns = t_ns;
    return &c;
  }
  const auto [it, inserted] = index_.try_emplace(key, static_cast<uint32_t>(cells_.size()));
  if (inserted) {
    if (static_cast<int64_t>(cells_.size()) >= config_.max_cells()) {
      index_.erase(it);
      ++refused_;
      return nullptr;
    }
    if (cells_.size() == cells_.capacity()) {
      // Grown by doubling, but never past the bound: the bound is memory.
      cells_.reserve(std::min<size_t>(std::max<size_t>(2 * cells_.capacity(), 1024), config_.max_cells()));
    }
    Cell made;
    made.key = key;
    cells_.push_back(made);
  }
  Cell& c = cells_[it->second];
  c.seen.Mark(SlotWindow::SlotOf(t_ns));
  c.last_seen_ns = t_ns;
  return &c;
}

void StaticSceneMap::Hit(Cell& c, const Eigen::Vector3d& p, int64_t t_ns) {
  // A surface learns only returns close to it across its thinnest axis (its
  // plane), so that a UAV next to a wall never becomes part of the wall,
  // while a sparsely seen roof still fills in along its plane. Close means
  // learn_sigmas of sigma_floor, not of the cell's own spread: a spread
  // widened by the stray returns it let in would widen the gate for more,
  // and a UAV hovering a metre from the wall for minutes would be absorbed.
  const Eigen::Vector3f local = Local(c, p);
  if (c.state == State::kStatic && c.shape.surface() &&
      c.shape.AcrossDistance(local) > static_cast<float>(config_.learn_sigmas() * config_.sigma_floor())) {
    return;
  }
  if (c.last_hit_ns != t_ns) {  // the scan's first learned return in the cell
    c.hits.Mark(SlotWindow::SlotOf(t_ns));
    c.last_hit_ns = t_ns;
    c.free_checks = 0;
    touched_.push_back(c.key);
  }
  c.shape.Add(local, static_cast<float>(config_.max_weight()));
}

uint64_t StaticSceneMap::PooledSlots(uint64_t key, int64_t t_ns, SlotWindow Cell::*window,
                                     bool with_static) const {
  const int64_t slot = SlotWindow::SlotOf(t_ns);
  uint64_t bits = 0;
  for (int n = 0; n < 27; ++n) {
    const Cell* cell = Find(NeighbourOf(key, n));
    if (cell != nullptr && (with_static || cell->state != State::kStatic)) bits |= (cell->*window).At(slot);
  }
  return bits;
}

bool StaticSceneMap::Persistent(uint64_t key, int64_t t_ns) const {
  // The slots of the cell and of its neighbours not yet static pool: a
  // sparsely seen surface (a facade edge-on at 35 m gets a return per cell
  // every few seconds) is hit often enough as a neighbourhood long before
  // each of its cells is.
  const uint64_t bits = PooledSlots(key, t_ns, &Cell::hits, /*with_static=*/false);
  return SlotWindow::Count(bits) >= config_.persist_scans() &&
         SlotWindow::OldestAge(bits) * SlotWindow::kSlotNs >= Nanoseconds(config_.persist_s());
}

bool StaticSceneMap::Stationary(const Eigen::Vector3d& p, int64_t t_ns) const {
  const std::optional<uint64_t> key = KeyOf(p);
  if (!key) return false;
  const uint64_t bits = PooledSlots(*key, t_ns, &Cell::seen, /*with_static=*/true);
  return SlotWindow::Count(bits) >= config_.persist_scans() &&
         SlotWindow::OldestAge(bits) * SlotWindow::kSlotNs >= Nanoseconds(config_.persist_s());
}

bool StaticSceneMap::Touch(const Cell& a, const Cell& b) const {
  const Eigen::Vector3f d = (MeanOf(b) - MeanOf(a)).cast<float>();
  const float distance = d.norm();
  if (!(distance > 1e-6f)) return true;
  const Eigen::Vector3f u = d / distance;
  // A cell of a few returns does not know its shape yet: it is taken to
  // fill itself evenly (sigma c / sqrt(12) every way), so that the sparse
  // cells of a far facade join up. Not towards static structure, though:
  // the stray return of a UAV hovering a metre from a wall, alone in its
  // cell, would join the wall, and the UAV's cells with it.
  const bool toward_static = a.state == State::kStatic || b.state == State::kStatic;
  const float even = static_cast<float>(config_.cell_size() / std::sqrt(12.0));
  const auto sigma = [&](const Cell& cell) {
    const float along = cell.shape.SigmaAlong(u);
    return cell.shape.weight() < kShapeWeight && !toward_static ? std::max(along, even) : along;
  };
  return distance - 2.0f * (sigma(a) + sigma(b)) < static_cast<float>(config_.touch_gap());
}

void StaticSceneMap::ResolveStructure(uint64_t seed, int64_t t_ns) {
  const Cell* start = Find(seed);
  if (start == nullptr || start->state != State::kCompact) return;
  // Breadth first through the compact cells joined to the seed: they become
  // static together when one touches a static cell or the means of those
  // hit within the last coactive_s span more than structure_extent less one
  // cell (a cell's own extent). Structure is there all at once; a slow UAV
  // leaves a trail of cells each hit for a while, one after the other, and
  // only the last few of them are recent. A compact group stays small, so
  // the walk is short; the bound only guards against a pathological one.
  constexpr size_t kMaxGroup = 512;
  const double span_limit = config_.structure_extent() - config_.cell_size();
  const int64_t coactive_ns = Nanoseconds(config_.coactive_s());
  group_.assign(1, seed);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  bool structure = false;
  for (size_t head = 0; head < group_.size() && group_.size() < kMaxGroup; ++head) {
    const Cell& from = *Find(group_[head]);
    if (t_ns - from.last_hit_ns <= coactive_ns) {
      lo = lo.cwiseMin(MeanOf(from));
      hi = hi.cwiseMax(MeanOf(from));
    }
    for (int n = 0; n < 27; ++n) {
      const uint64_t next = NeighbourOf(group_[head], n);
      const Cell* cell = Find(next);
      if (n == 13 || cell == nullptr || cell->state == State::kTransient || !Touch(from, *cell)) continue;
      if (cell->state == State::kStatic) {
        structure = true;
      } else if (std::find(group_.begin(), group_.end(), next) == group_.end()) {
        group_.push_back(next);
      }
    }
  }
  structure = structure || (hi - lo).maxCoeff() > span_limit || group_.size() >= kMaxGroup;
  if (!structure) return;
  for (uint64_t key : group_) cells_[index_.at(key)].state = State::kStatic;
}

bool StaticSceneMap::SeenThrough(const Eigen::Vector3d& mean, const RangeImage& image) const {
  const float nearest = image.NearestReturn(mean);
  const double range = (mean - image.origin()).norm();
  return nearest != 0.0f && nearest > range + config_.free_margin() + config_.free_margin_per_m() * range;
}

int StaticSceneMap::FreeChecksNeeded(const Cell& cell, const Eigen::Vector3d& mean, const RangeImage& image) const {
  const Eigen::Vector3d ray = mean - image.origin();
  const double range = ray.norm();
  // The bin's nearest return may come from any ray within a bin's angle of
  // the cell's direction. When the structure is narrower across the ray
  // than the bin is wide there, such a ray may have passed beside it, not
  // through it: a pole, a trunk, a UAV-sized blob far away, a roof seen at
  // grazing incidence. The evidence then counts in proportion to the width,
  // by asking for more checks; a thin structure that is really there is hit
  // again before that many checks pass and starts the count over.
  const double width = cell.shape.WidthAcross((ray / range).cast<float>());
  const double footprint = range * RangeImage::kBinAngle;
  const double needed = config_.free_checks() * std::max(1.0, footprint / width);
  return static_cast<int>(std::min(std::ceil(needed), 255.0));
}

void StaticSceneMap::Remove(size_t index) {
  index_.erase(cells_[index].key);
  if (index + 1 != cells_.size()) {
    cells_[index] = cells_.back();
    index_[cells_[index].key] = static_cast<uint32_t>(index);
  }
  cells_.pop_back();
}

void StaticSceneMap::Sweep(const RangeImage& image, int64_t t_ns) {
  const int64_t idle_ns = Nanoseconds(config_.idle_s());
  const int64_t forget_ns = Nanoseconds(config_.forget_s());
  const int64_t gap_ns = Nanoseconds(config_.gap_s());
  const double keep_sq = keep_radius_ * keep_radius_;
  const int64_t checks = std::min<int64_t>(config_.checks_per_scan(), static_cast<int64_t>(cells_.size()));
  for (int64_t n = 0; n < checks && !cells_.empty(); ++n) {
    if (cursor_ >= cells_.size()) cursor_ = 0;
    Cell& c = cells_[cursor_];
    // Masked returns keep a cell too: they tell whether a detection there
    // stays put.
    const int64_t unseen_ns = t_ns - c.last_seen_ns;
    const double range_sq = (CornerOf(c.key) - image.origin()).squaredNorm();
    if (range_sq > keep_sq || unseen_ns > (c.state == State::kStatic ? forget_ns : idle_ns)) {
      Remove(cursor_);
      continue;
    }
    const int64_t quiet_ns = t_ns - c.last_hit_ns;
    if (c.state != State::kTransient && quiet_ns > 0) {
      const Eigen::Vector3d mean = MeanOf(c);
      if (SeenThrough(mean, image) && ++c.free_checks >= FreeChecksNeeded(c, mean, image)) {
        freed_ += 1;
        Remove(cursor_);
        continue;
      }
    }
    if (c.state == State::kCompact) {
      if (quiet_ns > gap_ns) {
        // A UAV that hovered and left, or comes back now and then.
        c.state = State::kTransient;
      } else {
        // Covariances change as cells fill in: a compact group is looked
        // at again on every sweep.
        ResolveStructure(c.key, t_ns);
      }
    }
    ++cursor_;
  }
}

void StaticSceneMap::Learn(const ScanReturns& returns, const RangeImage& image, int64_t t_ns,
                           absl::Span<const Eigen::Vector3d> detections) {
  if (!origin_) {
    // On the lattice through G's origin, so that the cells of one place do
    // not depend on where the sensor started.
    origin_ = (image.origin() * inverse_cell_).array().floor().matrix() * config_.cell_size();
  }
  masked_.clear();
  if (config_.mask_radius() > 0.0) {
    for (const Eigen::Vector3d& d : detections) {
      if (!Stationary(d, t_ns)) masked_.push_back(d);
    }
  }
  const double mask_sq = config_.mask_radius() * config_.mask_radius();
  const auto near_masked = [&](const Eigen::Vector3d& p) {
    for (const Eigen::Vector3d& d : masked_) {
      if ((d - p).squaredNorm() < mask_sq) return true;
    }
    return false;
  };
  touched_.clear();
  for (size_t i = 0; i < returns.points.size(); ++i) {
    const Eigen::Vector3d& p = returns.points[i];
    // Before the first Learn nothing could be located.
    const std::optional<uint64_t> key = returns.keys[i] != kNoKey ? returns.keys[i] : KeyOf(p);
    Cell* cell = key ? Seen(*key, returns.cells[i], t_ns) : nullptr;
    if (!key) {
      ++refused_;
    } else if (cell != nullptr && !near_masked(p)) {
      Hit(*cell, p, t_ns);
    }
  }
  newly_persistent_.clear();
  for (uint64_t key : touched_) {
    Cell& cell = cells_[index_.at(key)];
    if (cell.shape.Stale()) cell.shape.Update(shape_options_);
    if (cell.state == State::kTransient && Persistent(key, t_ns)) newly_persistent_.push_back(key);
  }
  // Marked after all were decided, so that the order of the scan's returns
  // does not matter.
  for (uint64_t key : newly_persistent_) cells_[index_.at(key)].state = State::kCompact;
  for (uint64_t key : newly_persistent_) ResolveStructure(key, t_ns);
  for (uint64_t key : touched_) {
    // Level surfaces only (the thin axis within 37 degrees of vertical):
    // the ground, a roof; not a wall's foot or a crown's underside. And
    // surfaces that fill the cell: a handful of returns always lie on some
    // plane (three do exactly), and the top of a pole or a clump of a crown
    // seen four times made a "floor" 7 m up beside which a UAV stood.
    // And surfaces seen from above: what the sensor sees from below is the
    // underside of a crown or an eave, which nobody stands on (an upright
    // sensor on a mast never sees the ground near it; a crown's underside
    // 5 m up then made the floor for a UAV flying beside it).
    const Cell& cell = cells_[index_.at(key)];
    if (cell.state != State::kStatic) continue;
    const Eigen::Vector3d mean = MeanOf(cell);
    if (cell.shape.surface() && std::abs(cell.shape.thin_axis().z()) >= 0.8f && cell.shape.weight() >= kFloorWeight &&
        cell.shape.WidthAcross(cell.shape.thin_axis()) >= kFloorWidth && mean.z() < image.origin().z()) {
      floor_.Add(mean);
    }
  }
  Sweep(image, t_ns);
}

StaticSceneMap::CellReport StaticSceneMap::ReportAt(const Eigen::Vector3d& p, int64_t t_ns) const {
  const std::optional<uint64_t> key = KeyOf(p);
  const Cell* cell = key ? Find(*key) : nullptr;
  if (cell == nullptr) return {};
  CellReport report;
  report.state = cell->state == State::kStatic    ? CellState::kStatic
                 : cell->state == State::kCompact ? CellState::kCompact
                                                  : CellState::kTransient;
  report.weight = cell->shape.weight();
  report.hit_slots = SlotWindow::Count(cell->hits.At(SlotWindow::SlotOf(t_ns)));
  return report;
}

StaticMapStats StaticSceneMap::stats() const {
  StaticMapStats s;
  s.cells = static_cast<int64_t>(cells_.size());
  for (const Cell& c : cells_) {
    s.compact_cells += c.state == State::kCompact;
    s.static_cells += c.state == State::kStatic;
  }
  s.refused_points = refused_;
  s.freed_cells = freed_;
  // A flat_hash_map slot is the key-value pair plus one control byte.
  s.bytes = static_cast<int64_t>(
      cells_.capacity() * sizeof(Cell) + index_.capacity() * (sizeof(std::pair<uint64_t, uint32_t>) + 1) +
      (touched_.capacity() + newly_persistent_.capacity() + group_.capacity()) * sizeof(uint64_t) +
      masked_.capacity() * sizeof(Eigen::Vector3d)) + floor_.bytes();
  return s;
}

}  // namespace uavtrack::detect

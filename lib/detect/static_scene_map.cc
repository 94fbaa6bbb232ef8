#include "lib/detect/static_scene_map.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>


namespace uavtrack::detect {
namespace {

// Keys pack three cell coordinates of 21 bits each, offset so that they are
// never negative: +-2^20 cells about the origin (1,049 km at 1 m).
constexpr int kKeyBits = 21;
constexpr int64_t kKeyOffset = int64_t{1} << (kKeyBits - 1);
constexpr uint64_t kKeyMask = (uint64_t{1} << kKeyBits) - 1;
// One cell short of the key range, so that every neighbour has a key too.
constexpr int64_t kKeyLimit = kKeyOffset - 2;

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

// Returns a cell needs before its covariance is taken as its shape.
constexpr float kShapeWeight = 5.0f;

int64_t Nanoseconds(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

}  // namespace

StaticSceneMap::StaticSceneMap(const v1::StaticMapConfig& config, double r_max)
    : config_(config),
      keep_radius_(r_max + config.keep_margin()),
      inverse_cell_(1.0 / config.cell_size()),
      explain2_(config.explain_sigmas() * config.explain_sigmas()),
      learn2_(config.learn_sigmas() * config.learn_sigmas()) {}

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

const StaticSceneMap::Cell* StaticSceneMap::Find(uint64_t key) const {
  const auto it = index_.find(key);
  return it == index_.end() ? nullptr : &cells_[it->second];
}

double StaticSceneMap::Distance2(const Cell& cell, const Eigen::Vector3d& p) const {
  const Eigen::Vector3f d = (p - CornerOf(cell.key)).cast<float>() - cell.mean;
  return d.dot(cell.information * d);
}

bool StaticSceneMap::Explains(const Eigen::Vector3d& p) const {
  const std::optional<uint64_t> key = KeyOf(p);
  if (!key) return false;
  // The structure that can explain p lies in its own cell or, when p is
  // near a face, edge or corner, in the cells across it: the seven cells
  // towards the nearest corner cover every such case.
  const Eigen::Array3i own = Unpack(*key);
  const Eigen::Vector3d local = (p - CornerOf(*key)) * inverse_cell_;
  const Eigen::Array3i toward((local.x() < 0.5) ? -1 : 1, (local.y() < 0.5) ? -1 : 1, (local.z() < 0.5) ? -1 : 1);
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Array3i step((corner & 1) ? toward.x() : 0, (corner & 2) ? toward.y() : 0,
                              (corner & 4) ? toward.z() : 0);
    const Cell* cell = Find(Pack(own + step));
    if (cell != nullptr && cell->state == State::kStatic && Distance2(*cell, p) <= explain2_) return true;
  }
  return false;
}

uint64_t StaticSceneMap::ColumnOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d scaled = (p - *origin_).head<2>() / kFloorColumn;
  const auto axis = [](double v) {
    return static_cast<int>(std::clamp(std::floor(v), -static_cast<double>(kKeyLimit), static_cast<double>(kKeyLimit)));
  };
  return Pack(Eigen::Array3i(axis(scaled.x()), axis(scaled.y()), 0));
}

void StaticSceneMap::UpdateFloor(const Cell& cell) {
  const Eigen::Vector3d mean = CornerOf(cell.key) + cell.mean.cast<double>();
  const auto [it, inserted] = floor_.try_emplace(ColumnOf(mean), static_cast<float>(mean.z()));
  if (!inserted) it->second = std::min(it->second, static_cast<float>(mean.z()));
}

bool StaticSceneMap::NearFloor(const Eigen::Vector3d& p, double depth) const {
  if (!origin_ || !(depth > 0.0) || !p.allFinite()) return false;
  // The floor of the nearest ring of columns that knows one: the ground is
  // smooth enough that where it was never seen (beside an upright sensor
  // on a mast, whose field of view meets the ground only 20 m away, or in
  // an occlusion's shadow) the ground around it tells its height.
  const Eigen::Array3i column = Unpack(ColumnOf(p));
  for (int ring = 0; ring <= kFloorRings; ++ring) {
    std::optional<float> lowest;
    for (int dx = -ring; dx <= ring; ++dx) {
      for (int dy = -ring; dy <= ring; ++dy) {
        if (std::max(std::abs(dx), std::abs(dy)) != ring) continue;
        const auto it = floor_.find(Pack(column + Eigen::Array3i(dx, dy, 0)));
        if (it != floor_.end()) lowest = std::min(lowest.value_or(it->second), it->second);
      }
    }
    if (lowest) return p.z() - *lowest < depth;
  }
  return false;
}

void StaticSceneMap::Accumulate(Cell& cell, const Eigen::Vector3d& p) const {
  const float max_weight = static_cast<float>(config_.max_weight());
  if (cell.weight >= max_weight) {
    // Exponential forgetting: the statistics weigh the last ~max_weight returns.
    const float keep = (max_weight - 1.0f) / max_weight;
    cell.weight *= keep;
    cell.scatter *= keep;
  }
  const Eigen::Vector3f x = (p - CornerOf(cell.key)).cast<float>();
  cell.weight += 1.0f;
  const Eigen::Vector3f delta = x - cell.mean;
  cell.mean += delta / cell.weight;
  cell.scatter += delta * (x - cell.mean).transpose();
}

void StaticSceneMap::UpdateCovariance(Cell& cell) const {
  const float floor = static_cast<float>(config_.sigma_floor() * config_.sigma_floor());
  cell.covariance = cell.scatter / cell.weight;
  // Welford's update keeps the scatter symmetric only up to rounding.
  cell.covariance = (0.5f * (cell.covariance + cell.covariance.transpose())).eval();
  cell.covariance.diagonal().array() += floor;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eigen;
  eigen.computeDirect(cell.covariance);
  const Eigen::Vector3f variances = eigen.eigenvalues().cwiseMax(floor);
  const Eigen::Matrix3f& axes = eigen.eigenvectors();  // columns, by increasing variance
  cell.thin_axis = axes.col(0);
  cell.thin_sigma = std::sqrt(variances[0]);
  // A surface is seen a little at a time: a roof at grazing incidence along
  // a few curves of the pattern per scan, a wall at the edge of the field
  // of view or of an occlusion only when the observer sways. Along the axes
  // in which a cell's returns already spread (two floors or more), its
  // structure is taken to continue with sigma at least surface_sigma,
  // within the cell and past it, so that the next part of the surface to
  // come into view is explained before it has been learned. Never across
  // the thin axis (a UAV 1 m in front of a wall), never across a line (a
  // pole, an edge).
  const float spread = 4.0f * floor;
  const float even = static_cast<float>(config_.surface_sigma() * config_.surface_sigma());
  cell.information.setZero();
  for (int i = 0; i < 3; ++i) {
    const float variance = i > 0 && variances[i] >= spread ? std::max(variances[i], even) : variances[i];
    cell.information += axes.col(i) * axes.col(i).transpose() / variance;
  }
}

StaticSceneMap::Cell* StaticSceneMap::Seen(uint64_t key, int64_t t_ns) {
  const auto [it, inserted] = index_.try_emplace(key, static_cast<uint32_t>(cells_.size()));
  if (inserted) {
    if (static_cast<int64_t>(cells_.size()) >= config_.max_cells()) {
      index_.erase(it);
      ++refused_;
      return nullptr;
    }
    Cell made;
    made.key = key;
    made.seen_first_ns = t_ns;
    cells_.push_back(made);
  }
  Cell& c = cells_[it->second];
  if (t_ns - c.seen_last_ns > Nanoseconds(config_.gap_s())) c.seen_first_ns = t_ns;
  c.seen_last_ns = t_ns;
  return &c;
}

bool StaticSceneMap::Stationary(const Eigen::Vector3d& p, int64_t t_ns) const {
  const std::optional<uint64_t> key = KeyOf(p);
  if (!key) return false;
  const Eigen::Array3i centre = Unpack(*key);
  for (int n = 0; n < 27; ++n) {
    const Cell* cell = Find(Pack(centre + Eigen::Array3i(n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1)));
    if (cell != nullptr && t_ns - cell->seen_last_ns <= Nanoseconds(config_.gap_s()) &&
        t_ns - cell->seen_first_ns >= Nanoseconds(config_.persist_s())) {
      return true;
    }
  }
  return false;
}

void StaticSceneMap::Hit(uint64_t key, const Eigen::Vector3d& p, int64_t t_ns) {
  Cell* cell = Seen(key, t_ns);
  if (cell == nullptr) return;
  Cell& c = *cell;
  // Structure learns only returns close to it across its thinnest axis (its
  // plane), so that a UAV next to a wall never becomes part of the wall,
  // while a sparsely seen roof still fills in along its plane.
  if (c.state == State::kStatic) {
    const float across = c.thin_axis.dot((p - CornerOf(c.key)).cast<float>() - c.mean);
    if (std::abs(across) > static_cast<float>(config_.learn_sigmas()) * c.thin_sigma) return;
  }
  if (c.hit_scans == 0 || c.last_hit_ns != t_ns) {  // the scan's first return in the cell
    if (c.state == State::kTransient &&
        (c.hit_scans == 0 || t_ns - c.last_hit_ns > Nanoseconds(config_.gap_s()))) {
      c.first_hit_ns = t_ns;
      c.hit_scans = 0;
    }
    if (c.hit_scans < UINT16_MAX) ++c.hit_scans;
    c.last_hit_ns = t_ns;
    c.free_checks = 0;
    touched_.push_back(key);
  }
  Accumulate(c, p);
}

bool StaticSceneMap::Persistent(uint64_t key, int64_t t_ns) const {
  // The runs of the cell and of its neighbours not yet static pool their
  // hits: a sparsely seen surface (a facade edge-on at 35 m gets a return
  // per cell every few seconds) is hit often enough as a neighbourhood long
  // before each of its cells is.
  const Eigen::Array3i centre = Unpack(key);
  const int64_t gap_ns = Nanoseconds(config_.gap_s());
  int64_t scans = 0;
  int64_t first = t_ns;
  for (int n = 0; n < 27; ++n) {
    const Cell* cell = Find(Pack(centre + Eigen::Array3i(n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1)));
    if (cell == nullptr || cell->state == State::kStatic || cell->hit_scans == 0 ||
        t_ns - cell->last_hit_ns > gap_ns) {
      continue;
    }
    scans += cell->hit_scans;
    first = std::min(first, cell->first_hit_ns);
  }
  return scans >= config_.persist_scans() && t_ns - first >= Nanoseconds(config_.persist_s());
}

bool StaticSceneMap::Touch(const Cell& a, const Cell& b) const {
  const Eigen::Vector3f d = (CornerOf(b.key) - CornerOf(a.key)).cast<float>() + b.mean - a.mean;
  const float distance = d.norm();
  if (!(distance > 1e-6f)) return true;
  const Eigen::Vector3f u = d / distance;
  // A cell of a few returns does not know its shape yet: it is taken to
  // fill itself evenly (sigma c / sqrt(12) every way).
  const float even = static_cast<float>(config_.cell_size() / std::sqrt(12.0));
  const auto sigma = [&](const Cell& cell) {
    const float along = std::sqrt(u.dot(cell.covariance * u));
    return cell.weight < kShapeWeight ? std::max(along, even) : along;
  };
  const float sigma_a = sigma(a);
  const float sigma_b = sigma(b);
  return distance - 2.0f * (sigma_a + sigma_b) < static_cast<float>(config_.touch_gap());
}

void StaticSceneMap::ResolveStructure(uint64_t seed) {
  const Cell* start = Find(seed);
  if (start == nullptr || start->state != State::kCompact) return;
  // Breadth first through the compact cells joined to the seed: they become
  // static together when one touches a static cell or their means span more
  // than structure_extent less one cell (a cell's own extent). A compact
  // group stays smaller than that, so the walk is short; the bound only
  // guards against a pathological one.
  constexpr size_t kMaxGroup = 512;
  const double span_limit = config_.structure_extent() - config_.cell_size();
  group_.assign(1, seed);
  Eigen::Vector3d lo = CornerOf(seed) + start->mean.cast<double>(), hi = lo;
  bool structure = false;
  for (size_t head = 0; head < group_.size() && group_.size() < kMaxGroup; ++head) {
    const Cell& from = *Find(group_[head]);
    const Eigen::Array3i centre = Unpack(group_[head]);
    for (int n = 0; n < 27; ++n) {
      const uint64_t next = Pack(centre + Eigen::Array3i(n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1));
      const Cell* cell = Find(next);
      if (n == 13 || cell == nullptr || cell->state == State::kTransient || !Touch(from, *cell)) continue;
      if (cell->state == State::kStatic) {
        structure = true;
      } else if (std::find(group_.begin(), group_.end(), next) == group_.end()) {
        group_.push_back(next);
        const Eigen::Vector3d mean = CornerOf(next) + cell->mean.cast<double>();
        lo = lo.cwiseMin(mean);
        hi = hi.cwiseMax(mean);
      }
    }
  }
  structure = structure || (hi - lo).maxCoeff() > span_limit || group_.size() >= kMaxGroup;
  if (!structure) return;
  for (uint64_t key : group_) cells_[index_.at(key)].state = State::kStatic;
}

void StaticSceneMap::Remove(size_t index) {
  index_.erase(cells_[index].key);
  if (index + 1 != cells_.size()) {
    cells_[index] = cells_.back();
    index_[cells_[index].key] = static_cast<uint32_t>(index);
  }
  cells_.pop_back();
}

int StaticSceneMap::FreeChecksNeeded(const Cell& cell, const Eigen::Vector3d& mean,
                                     const RangeImage& image) const {
  const Eigen::Vector3d ray = mean - image.origin();
  const double range = ray.norm();
  // The bin's nearest return may come from any ray within a bin's angle of
  // the cell's direction. When the structure is narrower across the ray
  // (its two-sigma width, the narrower way across) than the bin is wide
  // there, such a ray may have passed beside it, not through it: a pole, a
  // trunk, a UAV-sized blob far away, a roof seen at grazing incidence. The
  // evidence then counts in proportion to the width, by asking for more
  // checks; a thin structure that is really there is hit again before that
  // many checks pass and starts the count over.
  const Eigen::Vector3f u = (ray / range).cast<float>();
  const Eigen::Vector3f e1 = u.unitOrthogonal();
  const Eigen::Vector3f e2 = u.cross(e1);
  const Eigen::Matrix3f& s = cell.covariance;
  const float a = e1.dot(s * e1), b = e1.dot(s * e2), c = e2.dot(s * e2);
  const float narrowest = 0.5f * (a + c) - std::sqrt(0.25f * (a - c) * (a - c) + b * b);
  const double width = 2.0 * std::sqrt(std::max(narrowest, 0.0f));
  const double footprint = range * RangeImage::kBinAngle;
  const double needed = config_.free_checks() * std::max(1.0, footprint / width);
  return static_cast<int>(std::min(std::ceil(needed), 255.0));
}

bool StaticSceneMap::SeenThrough(const Eigen::Vector3d& mean, const RangeImage& image) const {
  const float nearest = image.NearestReturn(mean);
  const double range = (mean - image.origin()).norm();
  return nearest != 0.0f && nearest > range + config_.free_margin() + config_.free_margin_per_m() * range;
}

void StaticSceneMap::Sweep(const RangeImage& image, int64_t t_ns) {
  const int64_t idle_ns = Nanoseconds(config_.idle_s());
  const int64_t forget_ns = Nanoseconds(config_.forget_s());
  const double keep_sq = keep_radius_ * keep_radius_;
  const int64_t checks = std::min<int64_t>(config_.checks_per_scan(), static_cast<int64_t>(cells_.size()));
  for (int64_t n = 0; n < checks && !cells_.empty(); ++n) {
    if (cursor_ >= cells_.size()) cursor_ = 0;
    Cell& c = cells_[cursor_];
    const Eigen::Vector3d mean = CornerOf(c.key) + c.mean.cast<double>();
    const double range_sq = (mean - image.origin()).squaredNorm();
    const int64_t quiet_ns = t_ns - c.last_hit_ns;
    // Masked returns (Learn) keep a cell too: its seen run tells whether a
    // detection there stays put.
    const int64_t unseen_ns = t_ns - std::max(c.last_hit_ns, c.seen_last_ns);
    if (range_sq > keep_sq || unseen_ns > (c.state == State::kStatic ? forget_ns : idle_ns)) {
      Remove(cursor_);
      continue;
    }
    if (c.state != State::kTransient && quiet_ns > 0 && SeenThrough(mean, image) &&
        ++c.free_checks >= FreeChecksNeeded(c, mean, image)) {
      freed_ += c.state == State::kStatic;
      Remove(cursor_);
      continue;
    }
    if (c.state == State::kCompact) {
      if (quiet_ns > Nanoseconds(config_.gap_s())) {
        // Persistence is a run of hits: a UAV that lingered and left, or
        // returns now and then, starts again.
        c.state = State::kTransient;
        c.hit_scans = 0;
      } else {
        // Covariances change as cells fill in: a compact group is looked
        // at again on every sweep.
        ResolveStructure(c.key);
      }
    }
    ++cursor_;
  }
}

void StaticSceneMap::Learn(absl::Span<const Eigen::Vector3d> points, const RangeImage& image, int64_t t_ns,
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
  newly_persistent_.clear();
  for (const Eigen::Vector3d& p : points) {
    const std::optional<uint64_t> key = KeyOf(p);
    if (!key) {
      ++refused_;
    } else if (near_masked(p)) {
      Seen(*key, t_ns);
    } else {
      Hit(*key, p, t_ns);
    }
  }
  for (uint64_t key : touched_) {
    Cell& cell = cells_[index_.at(key)];
    UpdateCovariance(cell);
    if (cell.state == State::kTransient && Persistent(key, t_ns)) newly_persistent_.push_back(key);
  }
  // Marked after all were decided, so that the order of the scan's returns
  // does not matter.
  for (uint64_t key : newly_persistent_) cells_[index_.at(key)].state = State::kCompact;
  for (uint64_t key : newly_persistent_) ResolveStructure(key);
  for (uint64_t key : touched_) {
    const Cell& cell = cells_[index_.at(key)];
    if (cell.state == State::kStatic) UpdateFloor(cell);
  }
  Sweep(image, t_ns);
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
      floor_.capacity() * (sizeof(std::pair<uint64_t, float>) + 1) +
      (touched_.capacity() + newly_persistent_.capacity() + group_.capacity()) * sizeof(uint64_t));
  return s;
}

}  // namespace uavtrack::detect

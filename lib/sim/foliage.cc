#include "lib/sim/foliage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/sim/portable_random.h"
#include "lib/sim/shape_validation.h"

namespace uavtrack::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Every clump is listed in the cells its bounding box touches once widened
// by this much, far beyond the rounding of the grid walk (about 1e-15 m):
// a hit on a cell wall is listed on both sides.
constexpr double kWidenM = 1e-6;

// Cells about the size of two large clumps: a clump touches a few cells,
// and a cell holds a few clumps. At most kMaxCellsPerAxis per axis.
constexpr double kTargetCellM = 0.35;
constexpr int kMaxCellsPerAxis = 32;

constexpr int kMaxClumps = 20'000;

// The three sway terms: relative frequency and weight of x, y and z.
constexpr double kSwayFrequency[3] = {1.0, 1.3, 0.7};
constexpr double kSwayWeight[3] = {1.0, 1.0, 0.3};

int CellIndex(double x, double lo, double cell, int dims) {
  return std::clamp(static_cast<int>(std::floor((x - lo) / cell)), 0, dims - 1);
}

}  // namespace

absl::StatusOr<std::shared_ptr<const LeafClumps>> LeafClumps::Create(std::vector<Sphere> clumps) {
  if (clumps.empty()) return absl::InvalidArgumentError("leaf clumps: none");
  for (size_t i = 0; i < clumps.size(); ++i) {
    // ValidateShape's checks, spelled out: it names its fields with a
    // string per check, a tenth of a crowded frame's time when thousands of
    // clumps are made every scan. It words the message when one fails.
    const Sphere& c = clumps[i];
    if (c.center.allFinite() && c.radius > 0.0 && std::isfinite(c.radius) && c.reflectivity >= 0.0 &&
        c.reflectivity <= 1.0) {
      continue;
    }
    const absl::StatusOr<Shape> valid = ValidateShape(c);
    return absl::InvalidArgumentError(absl::StrCat("leaf clump ", i, ": ", valid.status().message()));
  }
  auto leaves = std::shared_ptr<LeafClumps>(new LeafClumps(std::move(clumps)));
  leaves->BuildGrid();
  return std::shared_ptr<const LeafClumps>(std::move(leaves));
}

void LeafClumps::BuildGrid() {
  lo_ = Eigen::Vector3d::Constant(kInf);
  hi_ = Eigen::Vector3d::Constant(-kInf);
  for (const Sphere& s : clumps_) {
    lo_ = lo_.cwiseMin(s.center - Eigen::Vector3d::Constant(s.radius + kWidenM));
    hi_ = hi_.cwiseMax(s.center + Eigen::Vector3d::Constant(s.radius + kWidenM));
  }
  bounds_.center = (lo_ + hi_) / 2;
  bounds_.radius = 0.0;
  for (const Sphere& s : clumps_) {
    bounds_.radius = std::max(bounds_.radius, (s.center - bounds_.center).norm() + s.radius);
  }
  const Eigen::Vector3d extent = hi_ - lo_;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::clamp(static_cast<int>(std::ceil(extent[a] / kTargetCellM)), 1, kMaxCellsPerAxis);
    cell_[a] = extent[a] / dims_[a];
  }
  // Cells each clump touches, counted, then filled (CSR).
  auto for_each_cell = [&](const Sphere& s, auto&& visit) {
    Eigen::Vector3i from, to;
    for (int a = 0; a < 3; ++a) {
      from[a] = CellIndex(s.center[a] - s.radius - kWidenM, lo_[a], cell_[a], dims_[a]);
      to[a] = CellIndex(s.center[a] + s.radius + kWidenM, lo_[a], cell_[a], dims_[a]);
    }
    for (int k = from.z(); k <= to.z(); ++k) {
      for (int j = from.y(); j <= to.y(); ++j) {
        for (int i = from.x(); i <= to.x(); ++i) visit(i + dims_.x() * (j + dims_.y() * k));
      }
    }
  };
  const int cells = dims_.x() * dims_.y() * dims_.z();
  cell_start_.assign(cells + 1, 0);
  for (const Sphere& s : clumps_) for_each_cell(s, [&](int c) { ++cell_start_[c + 1]; });
  for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  indices_.resize(cell_start_[cells]);
  std::vector<int> next(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t n = 0; n < clumps_.size(); ++n) {
    for_each_cell(clumps_[n], [&](int c) { indices_[next[c]++] = static_cast<int>(n); });
  }
}

std::optional<double> LeafClumps::Intersect(const Ray& ray, double t_min, double t_max) const {
  // Where the ray is inside the grid's box (slabs), within (t_min, t_max).
  double t0 = t_min;
  double t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    const double d = ray.direction[a];
    if (d == 0.0) {
      if (ray.origin[a] < lo_[a] || ray.origin[a] > hi_[a]) return std::nullopt;
      continue;
    }
    double near = (lo_[a] - ray.origin[a]) / d;
    double far = (hi_[a] - ray.origin[a]) / d;
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
  }
  if (t0 > t1) return std::nullopt;
  // Walk the cells from t0 (Amanatides and Woo): next[a] is the t at which
  // the ray crosses into the next cell along axis a.
  const Eigen::Vector3d start = ray.origin + t0 * ray.direction;
  Eigen::Vector3i cell, step;
  Eigen::Vector3d next, delta;
  for (int a = 0; a < 3; ++a) {
    const double d = ray.direction[a];
    cell[a] = CellIndex(start[a], lo_[a], cell_[a], dims_[a]);
    step[a] = d > 0.0 ? 1 : -1;
    if (d == 0.0) {
      next[a] = kInf;
      delta[a] = kInf;
      continue;
    }
    const double wall = lo_[a] + (cell[a] + (d > 0.0 ? 1 : 0)) * cell_[a];
    next[a] = (wall - ray.origin[a]) / d;
    delta[a] = cell_[a] / std::abs(d);
  }
  double best = t_max;
  bool found = false;
  while (true) {
    const int c = cell.x() + dims_.x() * (cell.y() + dims_.y() * cell.z());
    for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::optional<double> t = sim::Intersect(ray, clumps_[indices_[k]], t_min, best);
      if (!t) continue;
      best = *t;
      found = true;
    }
    int axis = 0;
    if (next[1] < next[axis]) axis = 1;
    if (next[2] < next[axis]) axis = 2;
    const double exit = next[axis];
    // A hit within this cell or an earlier one is the nearest of all.
    if (found && best <= exit) return best;
    if (exit >= t1) break;
    cell[axis] += step[axis];
    if (cell[axis] < 0 || cell[axis] >= dims_[axis]) break;
    next[axis] += delta[axis];
  }
  if (!found) return std::nullopt;
  return best;
}

absl::StatusOr<SwayingCrown> SwayingCrown::Create(const CrownOptions& o) {
  auto bad = [](const std::string& what) { return absl::InvalidArgumentError(absl::StrCat("crown ", what)); };
  if (!o.center.allFinite()) return bad("center must be finite");
  if (!(o.radius_m > 0.0 && std::isfinite(o.radius_m))) return bad(absl::StrCat("radius_m = ", o.radius_m));
  if (!(o.optical_depth > 0.0 && std::isfinite(o.optical_depth))) {
    return bad(absl::StrCat("optical_depth = ", o.optical_depth));
  }
  if (!(o.min_clump_radius_m > 0.0 && o.min_clump_radius_m <= o.max_clump_radius_m &&
        o.max_clump_radius_m <= o.radius_m)) {
    return bad(absl::StrCat("clump radii ", o.min_clump_radius_m, "-", o.max_clump_radius_m,
                            ": must satisfy 0 < min <= max <= radius_m"));
  }
  if (!(o.sway_amplitude_m >= 0.0 && std::isfinite(o.sway_amplitude_m))) {
    return bad(absl::StrCat("sway_amplitude_m = ", o.sway_amplitude_m));
  }
  if (!(o.sway_period_s > 0.0 && std::isfinite(o.sway_period_s))) {
    return bad(absl::StrCat("sway_period_s = ", o.sway_period_s));
  }
  if (!(o.reflectivity >= 0.0 && o.reflectivity <= 1.0)) return bad(absl::StrCat("reflectivity = ", o.reflectivity));
  // E[r^2] of a radius uniform in [a, b].
  const double a = o.min_clump_radius_m, b = o.max_clump_radius_m;
  const double mean_square = a == b ? a * a : (b * b * b - a * a * a) / (3.0 * (b - a));
  const double count = std::round(o.optical_depth * (2.0 / 3.0) * o.radius_m * o.radius_m / mean_square);
  if (!(count <= kMaxClumps)) return bad(absl::StrCat("of ", count, " clumps: more than ", kMaxClumps));
  const int num_clumps = std::max(1, static_cast<int>(count));
  std::mt19937_64 rng(o.seed);
  auto clumps = std::make_shared<std::vector<Clump>>();
  clumps->reserve(num_clumps);
  for (int n = 0; n < num_clumps; ++n) {
    Clump clump;
    clump.rest.radius = Uniform(rng, a, b);
    clump.rest.reflectivity = o.reflectivity;
    Eigen::Vector3d v;
    do {
      v = Eigen::Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    } while (v.squaredNorm() > 1.0);
    clump.rest.center = o.center + (o.radius_m - clump.rest.radius) * v;
    for (int axis = 0; axis < 3; ++axis) {
      const double phase = Uniform(rng, 0.0, 2.0 * M_PI);
      clump.cos_phase[axis] = std::cos(phase);
      clump.sin_phase[axis] = std::sin(phase);
    }
    clumps->push_back(clump);
  }
  return SwayingCrown(o, std::move(clumps));
}

absl::StatusOr<Foliage> SwayingCrown::At(double t_s) const {
  if (!std::isfinite(t_s)) return absl::InvalidArgumentError(absl::StrCat("crown at t = ", t_s));
  Eigen::Vector3d sin_t, cos_t;
  for (int axis = 0; axis < 3; ++axis) {
    const double angle = 2.0 * M_PI * kSwayFrequency[axis] * t_s / options_.sway_period_s;
    sin_t[axis] = std::sin(angle);
    cos_t[axis] = std::cos(angle);
  }
  std::vector<Sphere> spheres;
  spheres.reserve(rest_->size());
  for (const Clump& clump : *rest_) {
    Sphere moved = clump.rest;
    for (int axis = 0; axis < 3; ++axis) {
      // sin(w t + p) = sin(w t) cos(p) + cos(w t) sin(p).
      moved.center[axis] += options_.sway_amplitude_m * kSwayWeight[axis] *
                            (sin_t[axis] * clump.cos_phase[axis] + cos_t[axis] * clump.sin_phase[axis]);
    }
    spheres.push_back(moved);
  }
  absl::StatusOr<std::shared_ptr<const LeafClumps>> leaves = LeafClumps::Create(std::move(spheres));
  if (!leaves.ok()) return leaves.status();
  return Foliage{*std::move(leaves), options_.reflectivity};
}

}  // namespace uavtrack::sim

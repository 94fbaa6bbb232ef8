#include "lib/sim/foliage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/sim/portable_random.h"
#include "lib/sim/shape_validation.h"

namespace uavtrack::sim {
namespace {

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

absl::StatusOr<std::shared_ptr<const LeafClumps>> LeafClumps::Create(std::vector<Sphere> clumps, double slack_m) {
  if (clumps.empty()) return absl::InvalidArgumentError("leaf clumps: none");
  if (!(slack_m >= 0.0 && std::isfinite(slack_m))) {
    return absl::InvalidArgumentError(absl::StrCat("leaf clumps: slack_m = ", slack_m, ": must be finite and >= 0"));
  }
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
  std::shared_ptr<const Grid> grid = BuildGrid(clumps, slack_m);
  return std::shared_ptr<const LeafClumps>(new LeafClumps(std::move(clumps), std::move(grid)));
}

absl::StatusOr<std::shared_ptr<const LeafClumps>> LeafClumps::Moved(std::vector<Eigen::Vector3d> centers) const {
  if (centers.size() != clumps_.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("leaf clumps: ", centers.size(), " centres for ", clumps_.size(), " clumps"));
  }
  std::vector<Sphere> moved = clumps_;
  for (size_t i = 0; i < centers.size(); ++i) {
    if (!centers[i].allFinite() || !((centers[i] - grid_->rest_centers[i]).norm() <= grid_->slack_m)) {
      return absl::InvalidArgumentError(
          absl::StrCat("leaf clump ", i, ": moved beyond its slack of ", grid_->slack_m, " m (or not finite)"));
    }
    moved[i].center = centers[i];
  }
  return std::shared_ptr<const LeafClumps>(new LeafClumps(std::move(moved), grid_));
}

std::shared_ptr<const LeafClumps::Grid> LeafClumps::BuildGrid(const std::vector<Sphere>& clumps, double slack_m) {
  auto grid = std::make_shared<Grid>();
  Grid& g = *grid;
  g.slack_m = slack_m;
  // Each clump's reach: its radius, the slack it may move by, the widening.
  auto reach = [&](const Sphere& s) { return s.radius + slack_m + kWidenM; };
  g.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  g.hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  for (const Sphere& s : clumps) {
    g.rest_centers.push_back(s.center);
    g.lo = g.lo.cwiseMin(s.center - Eigen::Vector3d::Constant(reach(s)));
    g.hi = g.hi.cwiseMax(s.center + Eigen::Vector3d::Constant(reach(s)));
  }
  g.bounds.center = (g.lo + g.hi) / 2;
  for (const Sphere& s : clumps) {
    g.bounds.radius = std::max(g.bounds.radius, (s.center - g.bounds.center).norm() + s.radius + slack_m);
  }
  const Eigen::Vector3d extent = g.hi - g.lo;
  for (int a = 0; a < 3; ++a) {
    g.dims[a] = std::clamp(static_cast<int>(std::ceil(extent[a] / kTargetCellM)), 1, kMaxCellsPerAxis);
    g.cell[a] = extent[a] / g.dims[a];
  }
  // Cells each clump may touch, counted, then filled (CSR).
  auto for_each_cell = [&](const Sphere& s, auto&& visit) {
    Eigen::Vector3i from, to;
    for (int a = 0; a < 3; ++a) {
      from[a] = CellIndex(s.center[a] - reach(s), g.lo[a], g.cell[a], g.dims[a]);
      to[a] = CellIndex(s.center[a] + reach(s), g.lo[a], g.cell[a], g.dims[a]);
    }
    for (int k = from.z(); k <= to.z(); ++k) {
      for (int j = from.y(); j <= to.y(); ++j) {
        for (int i = from.x(); i <= to.x(); ++i) visit(i + g.dims.x() * (j + g.dims.y() * k));
      }
    }
  };
  const int cells = g.dims.x() * g.dims.y() * g.dims.z();
  g.cell_start.assign(cells + 1, 0);
  for (const Sphere& s : clumps) for_each_cell(s, [&](int c) { ++g.cell_start[c + 1]; });
  for (int c = 0; c < cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
  g.indices.resize(g.cell_start[cells]);
  std::vector<int> next(g.cell_start.begin(), g.cell_start.end() - 1);
  for (size_t n = 0; n < clumps.size(); ++n) {
    for_each_cell(clumps[n], [&](int c) { g.indices[next[c]++] = static_cast<int>(n); });
  }
  return grid;
}

std::optional<double> LeafClumps::Intersect(const Ray& ray, double t_min, double t_max) const {
  const Grid& g = *grid_;
  // Where the ray is inside the grid's box (slabs), within (t_min, t_max).
  double t0 = t_min;
  double t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    const double d = ray.direction[a];
    if (d == 0.0) {
      if (ray.origin[a] < g.lo[a] || ray.origin[a] > g.hi[a]) return std::nullopt;
      continue;
    }
    double near = (g.lo[a] - ray.origin[a]) / d;
    double far = (g.hi[a] - ray.origin[a]) / d;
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
    cell[a] = CellIndex(start[a], g.lo[a], g.cell[a], g.dims[a]);
    step[a] = d > 0.0 ? 1 : -1;
    if (d == 0.0) {
      next[a] = std::numeric_limits<double>::infinity();
      delta[a] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double wall = g.lo[a] + (cell[a] + (d > 0.0 ? 1 : 0)) * g.cell[a];
    next[a] = (wall - ray.origin[a]) / d;
    delta[a] = g.cell[a] / std::abs(d);
  }
  double best = t_max;
  bool found = false;
  while (true) {
    const int c = cell.x() + g.dims.x() * (cell.y() + g.dims.y() * cell.z());
    for (int k = g.cell_start[c]; k < g.cell_start[c + 1]; ++k) {
      const std::optional<double> t = sim::Intersect(ray, clumps_[g.indices[k]], t_min, best);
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
    if (cell[axis] < 0 || cell[axis] >= g.dims[axis]) break;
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
  std::vector<Sphere> rest;
  auto phases = std::make_shared<std::vector<Phases>>();
  rest.reserve(num_clumps);
  phases->reserve(num_clumps);
  for (int n = 0; n < num_clumps; ++n) {
    Sphere clump;
    clump.radius = Uniform(rng, a, b);
    clump.reflectivity = o.reflectivity;
    Eigen::Vector3d v;
    do {
      v = Eigen::Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    } while (v.squaredNorm() > 1.0);
    clump.center = o.center + (o.radius_m - clump.radius) * v;
    Phases p;
    for (int axis = 0; axis < 3; ++axis) {
      const double phase = Uniform(rng, 0.0, 2.0 * M_PI);
      p.cos_phase[axis] = std::cos(phase);
      p.sin_phase[axis] = std::sin(phase);
    }
    rest.push_back(clump);
    phases->push_back(p);
  }
  // The farthest a clump sways from its rest, with room for rounding.
  double weights = 0.0;
  for (const double w : kSwayWeight) weights += w * w;
  const double slack = o.sway_amplitude_m * std::sqrt(weights) * (1.0 + 1e-9) + 1e-12;
  UAVTRACK_ASSIGN_OR_RETURN(std::shared_ptr<const LeafClumps> leaves, LeafClumps::Create(std::move(rest), slack));
  return SwayingCrown(o, std::move(leaves), std::move(phases));
}

absl::StatusOr<Foliage> SwayingCrown::At(double t_s) const {
  if (!std::isfinite(t_s)) return absl::InvalidArgumentError(absl::StrCat("crown at t = ", t_s));
  Eigen::Vector3d sin_t, cos_t;
  for (int axis = 0; axis < 3; ++axis) {
    const double angle = 2.0 * M_PI * kSwayFrequency[axis] * t_s / options_.sway_period_s;
    sin_t[axis] = std::sin(angle);
    cos_t[axis] = std::cos(angle);
  }
  const std::vector<Sphere>& rest = rest_->clumps();
  std::vector<Eigen::Vector3d> centers;
  centers.reserve(rest.size());
  for (size_t i = 0; i < rest.size(); ++i) {
    const Phases& p = (*phases_)[i];
    Eigen::Vector3d c = rest[i].center;
    for (int axis = 0; axis < 3; ++axis) {
      // sin(w t + p) = sin(w t) cos(p) + cos(w t) sin(p).
      c[axis] += options_.sway_amplitude_m * kSwayWeight[axis] *
                 (sin_t[axis] * p.cos_phase[axis] + cos_t[axis] * p.sin_phase[axis]);
    }
    centers.push_back(c);
  }
  UAVTRACK_ASSIGN_OR_RETURN(std::shared_ptr<const LeafClumps> leaves, rest_->Moved(std::move(centers)));
  return Foliage{std::move(leaves), options_.reflectivity};
}

}  // namespace uavtrack::sim

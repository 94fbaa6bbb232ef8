#include "lib/detect/dbscan.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <type_traits>

#include "lib/detect/point_grid.h"

namespace uavtrack::detect {
namespace {

// Squared distance exactly as FLANN's L2_Simple accumulates it, so that the
// neighbour relation matches PCL's radius search bit for bit.
inline float SquaredDistance(float ax, float ay, float az, float bx, float by,
                             float bz) {
  const float dx = ax - bx;
  const float dy = ay - by;
  const float dz = az - bz;
  float d = dx * dx;
  d += dy * dy;
  d += dz * dz;
  return d;
}

// PCL squares the radius in double and rounds once to float.
inline float SquaredRadius(float eps) {
  return static_cast<float>(static_cast<double>(eps) * static_cast<double>(eps));
}

struct FixedRadius {
  float r2;
  float operator()(int, int) const { return r2; }
};

struct PerPointRadius {
  const float* r2;  // per sorted point
  float operator()(int i, int j) const { return std::max(r2[i], r2[j]); }
};

// Union-find over cells in a reused vector; the lower index becomes the root.
int Find(std::vector<int>& parent, int a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];  // path halving
    a = parent[a];
  }
  return a;
}

void Union(std::vector<int>& parent, int a, int b) {
  a = Find(parent, a);
  b = Find(parent, b);
  if (a == b) return;
  if (b < a) std::swap(a, b);
  parent[b] = a;
}

// Core points: at least min_pts neighbours, the point itself included;
// counting stops at min_pts. The point's own cell goes first: on a surface it
// usually holds enough neighbours to end the count at once. (A point with a
// non-positive radius is not its own neighbour.) Indices are sorted positions.
template <typename Neighbours>
void MarkCorePoints(const PointGrid& grid, int min_pts, const Neighbours& neighbours,
                    std::vector<char>& core) {
  core.assign(grid.num_points(), min_pts <= 1 ? 1 : 0);
  if (min_pts <= 1) return;
  const int cells = grid.num_cells();
  for (int c = 0; c < cells; ++c) {
    for (int i = grid.cell_begin(c); i < grid.cell_end(c); ++i) {
      int count = 0;
      for (int j = grid.cell_begin(c); j < grid.cell_end(c) && count < min_pts; ++j) {
        count += neighbours(i, j);
      }
      for (const PointGrid::CellRange& r : grid.neighbour_ranges(c)) {
        if (count >= min_pts) break;
        for (int other = r.begin; other < r.end && count < min_pts; ++other) {
          if (other == c) continue;
          for (int j = grid.cell_begin(other); j < grid.cell_end(other) && count < min_pts; ++j) {
            count += neighbours(i, j);
          }
        }
      }
      core[i] = count >= min_pts;
    }
  }
}

// Per cell, its first core point; -1 for a cell without one.
void FindFirstCores(const PointGrid& grid, const std::vector<char>& core, std::vector<int>& first_core) {
  const int cells = grid.num_cells();
  first_core.assign(cells, -1);
  for (int c = 0; c < cells; ++c) {
    for (int i = grid.cell_begin(c); i < grid.cell_end(c); ++i) {
      if (core[i]) {
        first_core[c] = i;
        break;
      }
    }
  }
}

// Core points that are neighbours share a cluster (union-find over sorted
// positions). First within each cell, then between neighbouring cells: a pair
// of cells whose core points already form one cluster each, the same one, is
// skipped without a distance test, and the search between two such cells
// stops at the first neighbour pair. On the dense walls of a scan this visits
// a small fraction of the neighbour pairs. `whole` marks, per cell, that all
// its core points are already one cluster (once true, unions keep it true).
template <typename Neighbours>
void JoinCorePoints(const PointGrid& grid, const std::vector<char>& core, const std::vector<int>& first_core,
                    const Neighbours& neighbours, std::vector<int>& parent, std::vector<char>& whole) {
  const int cells = grid.num_cells();
  parent.resize(grid.num_points());
  std::iota(parent.begin(), parent.end(), 0);
  whole.assign(cells, 0);
  auto is_whole = [&](int c) {
    if (whole[c]) return true;
    const int root = Find(parent, first_core[c]);
    for (int i = first_core[c] + 1; i < grid.cell_end(c); ++i) {
      if (core[i] && Find(parent, i) != root) return false;
    }
    whole[c] = 1;
    return true;
  };
  for (int c = 0; c < cells; ++c) {
    if (first_core[c] < 0) continue;
    for (int i = first_core[c]; i < grid.cell_end(c); ++i) {
      if (!core[i]) continue;
      for (int j = i + 1; j < grid.cell_end(c); ++j) {
        if (core[j] && Find(parent, i) != Find(parent, j) && neighbours(i, j)) Union(parent, i, j);
      }
    }
  }
  for (int c = 0; c < cells; ++c) {
    if (first_core[c] < 0) continue;
    for (const PointGrid::CellRange& r : grid.neighbour_ranges(c)) {
      for (int other = std::max(r.begin, c + 1); other < r.end; ++other) {
        if (first_core[other] < 0) continue;
        const bool both_whole = is_whole(c) && is_whole(other);
        if (both_whole && Find(parent, first_core[c]) == Find(parent, first_core[other])) continue;
        bool done = false;
        for (int i = first_core[c]; i < grid.cell_end(c) && !done; ++i) {
          if (!core[i]) continue;
          for (int j = first_core[other]; j < grid.cell_end(other); ++j) {
            if (!core[j] || Find(parent, i) == Find(parent, j) || !neighbours(i, j)) continue;
            Union(parent, i, j);
            if (both_whole) {  // one pair joins the two cells entirely
              done = true;
              break;
            }
          }
        }
      }
    }
  }
}

// Border points join their nearest core neighbour (lower input index on a
// tie); -1 marks noise. anchor: the core point (sorted position) followed.
template <typename Neighbours>
void AnchorPoints(const PointGrid& grid, const std::vector<char>& core, const std::vector<int>& first_core,
                  const Neighbours& neighbours, std::vector<int>& anchor) {
  anchor.assign(grid.num_points(), -1);
  const int cells = grid.num_cells();
  for (int c = 0; c < cells; ++c) {
    for (int i = grid.cell_begin(c); i < grid.cell_end(c); ++i) {
      if (core[i]) {
        anchor[i] = i;
        continue;
      }
      float best = std::numeric_limits<float>::infinity();
      for (const PointGrid::CellRange& r : grid.neighbour_ranges(c)) {
        for (int other = r.begin; other < r.end; ++other) {
          if (first_core[other] < 0) continue;
          for (int j = first_core[other]; j < grid.cell_end(other); ++j) {
            if (!core[j] || !neighbours(i, j)) continue;
            const float d2 = SquaredDistance(grid.x(i), grid.y(i), grid.z(i), grid.x(j), grid.y(j), grid.z(j));
            if (d2 < best || (d2 == best && grid.original(j) < grid.original(anchor[i]))) {
              best = d2;
              anchor[i] = j;
            }
          }
        }
      }
    }
  }
}

}  // namespace

double AdaptiveEps(const v1::ClusteringConfig& config, double range) {
  return config.eps0() + config.alpha() * std::max(range - config.r_ref(), 0.0);
}

template <typename Radius>
void DbscanClusterer::Cluster(absl::Span<const Eigen::Vector3f> points, double max_eps,
                              int min_pts, Radius radius) {
  const int n = static_cast<int>(points.size());
  result_.label.assign(n, kNoise);
  result_.member.clear();
  result_.offset.assign(1, 0);
  // No points, or no radius: no neighbours, all noise (and no grid).
  if (n == 0 || !(max_eps > 0.0) || !std::isfinite(max_eps)) {
    grid_.Clear();
    return;
  }

  // Cells a little wider than the largest eps: the margin covers float
  // rounding in the distance test, which can call a pair neighbours when
  // its true distance exceeds eps by ~1e-7 eps. Neighbours then lie in the
  // same or adjacent cells.
  const PointGrid& grid = grid_;
  grid_.Assign(points, max_eps * (1.0 + 1e-5));
  grid_.BuildNeighbourRanges(1);
  if constexpr (std::is_same_v<Radius, PerPointRadius>) {
    sorted_r2_.resize(n);
    for (int s = 0; s < n; ++s) sorted_r2_[s] = r2_[grid.original(s)];
    radius.r2 = sorted_r2_.data();
  }
  auto neighbours = [&](int a, int b) {
    return SquaredDistance(grid.x(a), grid.y(a), grid.z(a), grid.x(b), grid.y(b), grid.z(b)) < radius(a, b);
  };
  MarkCorePoints(grid, min_pts, neighbours, core_);
  FindFirstCores(grid, core_, first_core_);
  JoinCorePoints(grid, core_, first_core_, neighbours, parent_, whole_);
  AnchorPoints(grid, core_, first_core_, neighbours, anchor_);
  NumberClusters();
}

// Numbers the clusters by their lowest input index and lists their members.
void DbscanClusterer::NumberClusters() {
  const int n = static_cast<int>(result_.label.size());
  sorted_position_.resize(n);
  for (int s = 0; s < n; ++s) sorted_position_[grid_.original(s)] = s;
  cluster_of_root_.assign(n, -1);
  size_.clear();
  for (int i = 0; i < n; ++i) {
    const int a = anchor_[sorted_position_[i]];
    if (a < 0) continue;
    int& cluster = cluster_of_root_[Find(parent_, a)];
    if (cluster < 0) {
      cluster = static_cast<int>(size_.size());
      size_.push_back(0);
    }
    result_.label[i] = cluster;
    ++size_[cluster];
  }
  result_.offset.resize(size_.size() + 1);
  for (size_t c = 0; c < size_.size(); ++c) result_.offset[c + 1] = result_.offset[c] + size_[c];
  result_.member.resize(result_.offset.back());
  fill_.assign(result_.offset.begin(), result_.offset.end() - 1);
  for (int i = 0; i < n; ++i) {
    if (result_.label[i] != kNoise) result_.member[fill_[result_.label[i]]++] = i;
  }
}

const Clustering& DbscanClusterer::Run(absl::Span<const Eigen::Vector3f> points, float eps,
                                       int min_pts) {
  Cluster(points, eps, min_pts, FixedRadius{SquaredRadius(eps)});
  return result_;
}

const Clustering& DbscanClusterer::RunPerPointEps(absl::Span<const Eigen::Vector3f> points,
                                                  absl::Span<const float> eps, int min_pts) {
  if (eps.size() != points.size()) {  // documented: all noise
    Cluster(points, 0.0, min_pts, PerPointRadius{nullptr});
    return result_;
  }
  r2_.resize(eps.size());
  float max_eps = 0.0f;
  for (size_t i = 0; i < eps.size(); ++i) {
    r2_[i] = eps[i] > 0.0f ? SquaredRadius(eps[i]) : 0.0f;  // NaN or <= 0: no neighbours
    max_eps = std::max(max_eps, eps[i]);
  }
  Cluster(points, max_eps, min_pts, PerPointRadius{nullptr});
  return result_;
}

Clustering Dbscan(absl::Span<const Eigen::Vector3f> points, float eps, int min_pts) {
  return DbscanClusterer().Run(points, eps, min_pts);
}

Clustering DbscanPerPointEps(absl::Span<const Eigen::Vector3f> points,
                             absl::Span<const float> eps, int min_pts) {
  return DbscanClusterer().RunPerPointEps(points, eps, min_pts);
}

}  // namespace uavtrack::detect

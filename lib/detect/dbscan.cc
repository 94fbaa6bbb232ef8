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

// Below eps / sqrt(3) a cell's diagonal is shorter than eps, so all points of
// one cell are neighbours of each other; the margin keeps that true after
// float rounding of the distance test.
constexpr double kCliqueCellFactor = (1.0 - 1e-4) / 1.7320508075688772;

}  // namespace

double AdaptiveEps(const v1::ClusteringConfig& config, double range) {
  return config.eps0() + config.alpha() * std::max(range - config.r_ref(), 0.0);
}

template <typename Radius>
void DbscanClusterer::Cluster(absl::Span<const Eigen::Vector3f> points, double min_eps,
                              double max_eps, int min_pts, Radius radius) {
  Clustering& result = result_;
  const int n = static_cast<int>(points.size());
  result.label.assign(n, kNoise);
  result.member.clear();
  result.offset.assign(1, 0);
  if (n == 0) return;

  PointGrid& grid = grid_;
  grid.Assign(points, min_eps * kCliqueCellFactor);
  // Any two neighbours (closer than max_eps, plus float slop) lie this many
  // cells apart at most.
  grid.BuildNeighbourLists(static_cast<int>(std::ceil(max_eps * (1.0 + 1e-5) / grid.cell_side())));
  if constexpr (std::is_same_v<Radius, PerPointRadius>) {
    sorted_r2_.resize(n);
    for (int s = 0; s < n; ++s) sorted_r2_[s] = r2_[grid.original(s)];
    radius.r2 = sorted_r2_.data();
  }
  auto neighbours = [&](int a, int b) {
    return SquaredDistance(grid.x(a), grid.y(a), grid.z(a), grid.x(b), grid.y(b), grid.z(b)) < radius(a, b);
  };

  // Core points: at least min_pts neighbours, the point itself included. A
  // cell holding min_pts points makes all of them core at once.
  const int cells = grid.num_cells();
  std::vector<char>& core = core_;
  std::vector<char>& cell_has_core = cell_has_core_;
  core.assign(n, 0);
  cell_has_core.assign(cells, 0);
  for (int c = 0; c < cells; ++c) {
    if (grid.cell_end(c) - grid.cell_begin(c) >= min_pts) {
      std::fill(core.begin() + grid.cell_begin(c), core.begin() + grid.cell_end(c), 1);
      cell_has_core[c] = 1;
      continue;
    }
    for (int i = grid.cell_begin(c); i < grid.cell_end(c); ++i) {
      int count = 0;
      for (int other : grid.neighbour_cells(c)) {
        for (int j = grid.cell_begin(other); j < grid.cell_end(other) && count < min_pts; ++j) {
          count += neighbours(i, j);
        }
        if (count >= min_pts) break;
      }
      core[i] = count >= min_pts;
      cell_has_core[c] |= core[i];
    }
  }

  // The core points of one cell are neighbours, so one cluster: clusters are
  // joined cell by cell. Two cells are joined by the first core pair found
  // closer than eps, and not searched at all once already joined.
  std::vector<int>& parent = parent_;
  parent.resize(cells);
  std::iota(parent.begin(), parent.end(), 0);
  for (int c = 0; c < cells; ++c) {
    if (!cell_has_core[c]) continue;
    for (int other : grid.neighbour_cells(c)) {
      if (other <= c || !cell_has_core[other] || Find(parent, c) == Find(parent, other)) continue;
      bool joined = false;
      for (int i = grid.cell_begin(c); i < grid.cell_end(c) && !joined; ++i) {
        if (!core[i]) continue;
        for (int j = grid.cell_begin(other); j < grid.cell_end(other); ++j) {
          if (core[j] && neighbours(i, j)) {
            Union(parent, c, other);
            joined = true;
            break;
          }
        }
      }
    }
  }

  // Border points join their nearest core neighbour (lower input index on a
  // tie); -1 marks noise. anchor: the core point (sorted position) followed.
  std::vector<int>& anchor = anchor_;
  anchor.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    if (core[i]) {
      anchor[i] = i;
      continue;
    }
    float best = std::numeric_limits<float>::infinity();
    for (int other : grid.neighbour_cells(grid.cell_of(i))) {
      if (!cell_has_core[other]) continue;
      for (int j = grid.cell_begin(other); j < grid.cell_end(other); ++j) {
        if (!core[j] || !neighbours(i, j)) continue;
        const float d2 = SquaredDistance(grid.x(i), grid.y(i), grid.z(i), grid.x(j), grid.y(j), grid.z(j));
        if (d2 < best || (d2 == best && grid.original(j) < grid.original(anchor[i]))) {
          best = d2;
          anchor[i] = j;
        }
      }
    }
  }

  // Number clusters by their lowest input index.
  std::vector<int>& sorted_position = sorted_position_;
  sorted_position.resize(n);
  for (int s = 0; s < n; ++s) sorted_position[grid.original(s)] = s;
  std::vector<int>& cluster_of_root = cluster_of_root_;
  cluster_of_root.assign(cells, -1);
  std::vector<int>& size = size_;
  size.clear();
  for (int i = 0; i < n; ++i) {
    const int a = anchor[sorted_position[i]];
    if (a < 0) continue;
    int& cluster = cluster_of_root[Find(parent, grid.cell_of(a))];
    if (cluster < 0) {
      cluster = static_cast<int>(size.size());
      size.push_back(0);
    }
    result.label[i] = cluster;
    ++size[cluster];
  }
  result.offset.resize(size.size() + 1);
  for (size_t c = 0; c < size.size(); ++c) result.offset[c + 1] = result.offset[c] + size[c];
  result.member.resize(result.offset.back());
  fill_.assign(result.offset.begin(), result.offset.end() - 1);
  for (int i = 0; i < n; ++i) {
    if (result.label[i] != kNoise) result.member[fill_[result.label[i]]++] = i;
  }
}

const Clustering& DbscanClusterer::Run(absl::Span<const Eigen::Vector3f> points, float eps,
                                       int min_pts) {
  Cluster(points, eps, eps, min_pts, FixedRadius{SquaredRadius(eps)});
  return result_;
}

const Clustering& DbscanClusterer::RunPerPointEps(absl::Span<const Eigen::Vector3f> points,
                                                  absl::Span<const float> eps, int min_pts) {
  r2_.resize(eps.size());
  float min_eps = std::numeric_limits<float>::infinity(), max_eps = 0.0f;
  for (size_t i = 0; i < eps.size(); ++i) {
    r2_[i] = SquaredRadius(eps[i]);
    min_eps = std::min(min_eps, eps[i]);
    max_eps = std::max(max_eps, eps[i]);
  }
  Cluster(points, min_eps, max_eps, min_pts, PerPointRadius{nullptr});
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

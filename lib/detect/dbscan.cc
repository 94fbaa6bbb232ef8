#include "lib/detect/dbscan.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <type_traits>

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

// Sorts (key, value) pairs by key with an LSD radix sort, 11 bits a pass.
void RadixSortByKey(std::vector<uint64_t>* keys, std::vector<int>* values,
                    int key_bits) {
  constexpr int kDigitBits = 11;
  constexpr size_t kBuckets = size_t{1} << kDigitBits;
  const size_t n = keys->size();
  std::vector<uint64_t> key_tmp(n);
  std::vector<int> value_tmp(n);
  std::vector<size_t> count(kBuckets);
  for (int shift = 0; shift < key_bits; shift += kDigitBits) {
    std::fill(count.begin(), count.end(), 0);
    for (uint64_t k : *keys) ++count[(k >> shift) & (kBuckets - 1)];
    size_t sum = 0;
    for (size_t& c : count) {
      const size_t here = c;
      c = sum;
      sum += here;
    }
    for (size_t i = 0; i < n; ++i) {
      const size_t at = count[((*keys)[i] >> shift) & (kBuckets - 1)]++;
      key_tmp[at] = (*keys)[i];
      value_tmp[at] = (*values)[i];
    }
    keys->swap(key_tmp);
    values->swap(value_tmp);
  }
}

// Points sorted by grid cell, with every cell's list of neighbour cells (the
// 3x3x3 block around it that is occupied). Cell side >= the largest eps, so
// any two neighbours lie in the same or adjacent cells.
class CellGrid {
 public:
  CellGrid(absl::Span<const Eigen::Vector3f> points, double max_eps) {
    const int n = static_cast<int>(points.size());
    Eigen::Vector3d lo = points[0].cast<double>(), hi = lo;
    for (const Eigen::Vector3f& p : points) {
      lo = lo.cwiseMin(p.cast<double>());
      hi = hi.cwiseMax(p.cast<double>());
    }
    // The margin covers float rounding in the distance test, which can call
    // a pair neighbours when its true distance exceeds eps by ~1e-7 eps.
    double side = max_eps * (1.0 + 1e-5);
    // Cells are numbered with one 62-bit key, one cell of padding on each
    // side so that neighbour offsets never wrap. Larger cells stay correct
    // (only slower), so a huge extent just coarsens the grid.
    Eigen::Array3d span;
    for (;;) {
      span = ((hi - lo).array() / side).floor() + 3.0;
      if (span.prod() < 4e18) break;
      side *= 2.0;
    }
    ny_ = static_cast<uint64_t>(span[1]);
    nz_ = static_cast<uint64_t>(span[2]);
    const int key_bits =
        static_cast<int>(std::ceil(std::log2(std::max(2.0, span.prod()))));

    std::vector<uint64_t> keys(n);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Array3d c =
          ((points[i].cast<double>() - lo).array() / side).floor() + 1.0;
      keys[i] = (static_cast<uint64_t>(c[0]) * ny_ + static_cast<uint64_t>(c[1])) * nz_ +
                static_cast<uint64_t>(c[2]);
      order[i] = i;
    }
    RadixSortByKey(&keys, &order, key_bits);

    original_ = std::move(order);
    x_.resize(n);
    y_.resize(n);
    z_.resize(n);
    cell_of_.resize(n);
    for (int s = 0; s < n; ++s) {
      const Eigen::Vector3f& p = points[original_[s]];
      x_[s] = p.x();
      y_[s] = p.y();
      z_[s] = p.z();
      if (s == 0 || keys[s] != keys[s - 1]) {
        cell_key_.push_back(keys[s]);
        cell_begin_.push_back(s);
      }
      cell_of_[s] = static_cast<int>(cell_key_.size()) - 1;
    }
    cell_begin_.push_back(n);
    BuildNeighbourCells();
  }

  int num_points() const { return static_cast<int>(original_.size()); }
  int original(int s) const { return original_[s]; }
  int cell_of(int s) const { return cell_of_[s]; }
  int cell_begin(int c) const { return cell_begin_[c]; }
  int cell_end(int c) const { return cell_begin_[c + 1]; }
  absl::Span<const int> neighbour_cells(int c) const {
    return absl::MakeConstSpan(neighbours_).subspan(
        neighbour_offset_[c], neighbour_offset_[c + 1] - neighbour_offset_[c]);
  }
  float SquaredDistanceBetween(int a, int b) const {
    return SquaredDistance(x_[a], y_[a], z_[a], x_[b], y_[b], z_[b]);
  }

 private:
  // For every cell, the occupied cells of its 3x3x3 block, ascending. The
  // nine columns (dx, dy) each hold z-1..z+1 as consecutive keys, and as the
  // cells are visited in key order each column's start only moves forward.
  void BuildNeighbourCells() {
    const int cells = static_cast<int>(cell_key_.size());
    int64_t column_offset[9];
    int cursor[9];
    int k = 0;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        column_offset[k] = (dx * static_cast<int64_t>(ny_) + dy) * static_cast<int64_t>(nz_);
        cursor[k++] = 0;
      }
    }
    neighbour_offset_.reserve(cells + 1);
    neighbours_.reserve(static_cast<size_t>(cells) * 9);
    for (int c = 0; c < cells; ++c) {
      neighbour_offset_.push_back(static_cast<int>(neighbours_.size()));
      for (int col = 0; col < 9; ++col) {
        const uint64_t first = cell_key_[c] + column_offset[col] - 1;
        const uint64_t last = first + 2;
        int& at = cursor[col];
        while (at < cells && cell_key_[at] < first) ++at;
        for (int m = at; m < cells && cell_key_[m] <= last; ++m) neighbours_.push_back(m);
      }
    }
    neighbour_offset_.push_back(static_cast<int>(neighbours_.size()));
  }

  uint64_t ny_ = 0, nz_ = 0;
  std::vector<float> x_, y_, z_;  // coordinates in sorted order
  std::vector<int> original_;     // sorted position -> input index
  std::vector<int> cell_of_;      // sorted position -> cell
  std::vector<uint64_t> cell_key_;
  std::vector<int> cell_begin_;
  std::vector<int> neighbour_offset_;
  std::vector<int> neighbours_;
};

class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int a) {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];  // path halving
      a = parent_[a];
    }
    return a;
  }
  // Returns the new root.
  int Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return a;
    if (b < a) std::swap(a, b);
    parent_[b] = a;
    return a;
  }

 private:
  std::vector<int> parent_;
};

template <typename Radius>
Clustering Run(absl::Span<const Eigen::Vector3f> points, double max_eps,
               int min_pts, const Radius& radius_of_sorted_pair,
               const std::vector<float>* per_point_r2_input) {
  Clustering result;
  const int n = static_cast<int>(points.size());
  result.label.assign(n, kNoise);
  result.offset.push_back(0);
  if (n == 0) return result;

  CellGrid grid(points, max_eps);
  // A per-point radius must follow the points into sorted order.
  std::vector<float> sorted_r2;
  Radius radius = radius_of_sorted_pair;
  if constexpr (std::is_same_v<Radius, PerPointRadius>) {
    sorted_r2.resize(n);
    for (int s = 0; s < n; ++s) sorted_r2[s] = (*per_point_r2_input)[grid.original(s)];
    radius.r2 = sorted_r2.data();
  }

  // Core points: at least min_pts neighbours, the point itself included.
  std::vector<char> core(n, min_pts <= 1 ? 1 : 0);
  if (min_pts > 1) {
    for (int i = 0; i < n; ++i) {
      int count = 0;
      for (int c : grid.neighbour_cells(grid.cell_of(i))) {
        for (int j = grid.cell_begin(c); j < grid.cell_end(c); ++j) {
          if (grid.SquaredDistanceBetween(i, j) < radius(i, j) && ++count >= min_pts) break;
        }
        if (count >= min_pts) break;
      }
      core[i] = count >= min_pts;
    }
  }

  // Core points that are neighbours share a cluster. Each pair is looked at
  // once (j > i), and not at all when the two are already joined.
  DisjointSets sets(n);
  for (int i = 0; i < n; ++i) {
    if (!core[i]) continue;
    int root = sets.Find(i);
    const int own_cell = grid.cell_of(i);
    for (int c : grid.neighbour_cells(own_cell)) {
      if (c < own_cell) continue;
      for (int j = std::max(grid.cell_begin(c), i + 1); j < grid.cell_end(c); ++j) {
        if (!core[j] || sets.Find(j) == root) continue;
        if (grid.SquaredDistanceBetween(i, j) < radius(i, j)) root = sets.Union(root, j);
      }
    }
  }

  // Border points join their nearest core neighbour (lower input index on a
  // tie); -1 marks noise. Indexed by sorted position.
  std::vector<int> anchor(n, -1);
  for (int i = 0; i < n; ++i) {
    if (core[i]) {
      anchor[i] = i;
      continue;
    }
    float best = std::numeric_limits<float>::infinity();
    for (int c : grid.neighbour_cells(grid.cell_of(i))) {
      for (int j = grid.cell_begin(c); j < grid.cell_end(c); ++j) {
        if (!core[j]) continue;
        const float d2 = grid.SquaredDistanceBetween(i, j);
        if (d2 >= radius(i, j)) continue;
        if (d2 < best || (d2 == best && grid.original(j) < grid.original(anchor[i]))) {
          best = d2;
          anchor[i] = j;
        }
      }
    }
  }

  // Number clusters by their lowest input index.
  std::vector<int> sorted_position(n);
  for (int s = 0; s < n; ++s) sorted_position[grid.original(s)] = s;
  std::vector<int> cluster_of_root(n, -1);
  std::vector<int> size;
  for (int i = 0; i < n; ++i) {
    const int a = anchor[sorted_position[i]];
    if (a < 0) continue;
    int& cluster = cluster_of_root[sets.Find(a)];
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
  std::vector<int> fill(result.offset.begin(), result.offset.end() - 1);
  for (int i = 0; i < n; ++i) {
    if (result.label[i] != kNoise) result.member[fill[result.label[i]]++] = i;
  }
  return result;
}

}  // namespace

double AdaptiveEps(const v1::ClusteringConfig& config, double range) {
  return config.eps0() + config.alpha() * std::max(range - config.r_ref(), 0.0);
}

Clustering Dbscan(absl::Span<const Eigen::Vector3f> points, float eps, int min_pts) {
  return Run(points, eps, min_pts, FixedRadius{SquaredRadius(eps)}, nullptr);
}

Clustering DbscanPerPointEps(absl::Span<const Eigen::Vector3f> points,
                             absl::Span<const float> eps, int min_pts) {
  std::vector<float> r2(eps.size());
  float max_eps = 0.0f;
  for (size_t i = 0; i < eps.size(); ++i) {
    r2[i] = SquaredRadius(eps[i]);
    max_eps = std::max(max_eps, eps[i]);
  }
  return Run(points, max_eps, min_pts, PerPointRadius{nullptr}, &r2);
}

}  // namespace uavtrack::detect

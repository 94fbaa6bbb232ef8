// A uniform grid over a point cloud for fixed-radius neighbour queries, the
// spatial index behind DBSCAN and the clearance check. Points are grouped by
// cell; a neighbourhood is a handful of ranges of consecutive cells, so
// queries touch contiguous memory and a grid kept across scans allocates
// nothing once warm.
#ifndef UAVTRACK_DETECT_POINT_GRID_H_
#define UAVTRACK_DETECT_POINT_GRID_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "absl/types/span.h"

namespace uavtrack::detect {

class PointGrid {
 public:
  PointGrid() = default;
  PointGrid(absl::Span<const Eigen::Vector3f> points, double cell_side) { Assign(points, cell_side); }

  // Indexes `points` (finite, not empty) with cells of side `cell_side`
  // (finite, > 0), reusing this grid's memory. A cloud too large for the
  // cell numbering at this size gets larger cells (queries stay exact, only
  // slower).
  void Assign(absl::Span<const Eigen::Vector3f> points, double cell_side);

  // Back to the empty grid (keeps the memory).
  void Clear();

  int num_points() const { return static_cast<int>(original_.size()); }
  int num_cells() const { return static_cast<int>(cell_key_.size()); }
  double cell_side() const { return side_; }

  // Points are addressed by their position s in cell order.
  int original(int s) const { return original_[s]; }  // index in the input
  int cell_begin(int c) const { return cell_begin_[c]; }
  int cell_end(int c) const { return cell_begin_[c + 1]; }
  float x(int s) const { return x_[s]; }
  float y(int s) const { return y_[s]; }
  float z(int s) const { return z_[s]; }

  // Consecutive cells [begin, end): one (x, y) column of a neighbourhood.
  struct CellRange {
    int begin = 0;
    int end = 0;
  };

  // For every cell, the occupied cells at most `reach` cells away along each
  // axis (itself included), as (2 reach + 1)^2 column ranges in ascending
  // order, empty ones included. Replaces any earlier ranges.
  void BuildNeighbourRanges(int reach);
  absl::Span<const CellRange> neighbour_ranges(int c) const {
    return absl::MakeConstSpan(ranges_).subspan(static_cast<size_t>(c) * columns_, columns_);
  }

  // Calls visit(s) for every point in the cells that the cube of half-side
  // `radius` around `p` touches (a superset of the points within `radius`);
  // stops early when visit returns false.
  template <typename Visit>
  void VisitNear(const Eigen::Vector3f& p, double radius, Visit visit) const;

 private:
  // Cell coordinates of a point (may lie outside the grid; clamped to
  // [-1, max(nx, ny, nz)] before the conversion to int).
  Eigen::Array3i CellCoords(const Eigen::Vector3f& p) const {
    const double limit = static_cast<double>(std::max({nx_, ny_, nz_}));
    Eigen::Array3i c;
    for (int a = 0; a < 3; ++a) {
      const double v = std::floor((static_cast<double>(p[a]) - origin_[a]) * inverse_side_);
      c[a] = static_cast<int>(std::min(std::max(v, -1.0), limit));
    }
    return c;
  }
  uint64_t Key(int cx, int cy, int cz) const {
    return (static_cast<uint64_t>(cx) * ny_ + static_cast<uint64_t>(cy)) * nz_ + static_cast<uint64_t>(cz);
  }
  // First cell whose key is >= key.
  int LowerBound(uint64_t key) const;

  Eigen::Vector3d origin_;
  double side_ = 0;
  double inverse_side_ = 0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<float> x_, y_, z_;  // coordinates in cell order
  std::vector<int> original_;
  std::vector<uint64_t> cell_key_;
  std::vector<Eigen::Array3i> cell_coords_;  // (x, y, z) of each cell
  std::vector<int> cell_begin_;  // num_cells() + 1 entries
  int columns_ = 0;
  std::vector<CellRange> ranges_;  // columns_ per cell
  // Scratch of Assign, kept for its capacity.
  std::vector<uint64_t> keys_, key_tmp_;
  std::vector<int> index_tmp_;
};

template <typename Visit>
void PointGrid::VisitNear(const Eigen::Vector3f& p, double radius, Visit visit) const {
  const Eigen::Vector3f span = Eigen::Vector3f::Constant(static_cast<float>(radius));
  const Eigen::Array3i lo = CellCoords(p - span).max(0);
  const Eigen::Array3i hi = CellCoords(p + span).min(Eigen::Array3i(nx_ - 1, ny_ - 1, nz_ - 1));
  for (int cx = lo.x(); cx <= hi.x(); ++cx) {
    for (int cy = lo.y(); cy <= hi.y(); ++cy) {
      if (lo.z() > hi.z()) return;
      const uint64_t last = Key(cx, cy, hi.z());
      for (int c = LowerBound(Key(cx, cy, lo.z())); c < num_cells() && cell_key_[c] <= last; ++c) {
        for (int s = cell_begin(c); s < cell_end(c); ++s) {
          if (!visit(s)) return;
        }
      }
    }
  }
}

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_POINT_GRID_H_

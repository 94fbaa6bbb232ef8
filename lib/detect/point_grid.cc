#include "lib/detect/point_grid.h"

#include <algorithm>
#include <cmath>

namespace uavtrack::detect {
namespace {

// Sorts (key, value) pairs by key with an LSD radix sort, 11 bits a pass:
// linear in the number of points, where std::sort would dominate a scan.
void RadixSortByKey(std::vector<uint64_t>* keys, std::vector<int>* values, int key_bits,
                    std::vector<uint64_t>* key_tmp_buffer, std::vector<int>* value_tmp_buffer) {
  constexpr int kDigitBits = 11;
  constexpr size_t kBuckets = size_t{1} << kDigitBits;
  const size_t n = keys->size();
  std::vector<uint64_t>& key_tmp = *key_tmp_buffer;
  std::vector<int>& value_tmp = *value_tmp_buffer;
  key_tmp.resize(n);
  value_tmp.resize(n);
  size_t count[kBuckets];
  for (int shift = 0; shift < key_bits; shift += kDigitBits) {
    std::fill(count, count + kBuckets, 0);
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

}  // namespace

void PointGrid::Assign(absl::Span<const Eigen::Vector3f> points, double cell_side) {
  const int n = static_cast<int>(points.size());
  Eigen::Vector3d lo = points[0].cast<double>(), hi = lo;
  for (const Eigen::Vector3f& p : points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  origin_ = lo;
  side_ = cell_side;
  // Cells are numbered with one 62-bit key, and their coordinates must fit
  // an int.
  Eigen::Array3d cells;
  for (;;) {
    cells = ((hi - lo).array() / side_).floor() + 1.0;
    if (cells.prod() < 4e18 && cells.maxCoeff() < 1e9) break;
    side_ *= 2.0;
  }
  inverse_side_ = 1.0 / side_;
  nx_ = static_cast<int>(cells[0]);
  ny_ = static_cast<int>(cells[1]);
  nz_ = static_cast<int>(cells[2]);
  const int key_bits = static_cast<int>(std::ceil(std::log2(std::max(2.0, cells.prod()))));

  std::vector<uint64_t>& keys = keys_;
  keys.resize(n);
  original_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Array3i c = CellCoords(points[i]).min(Eigen::Array3i(nx_ - 1, ny_ - 1, nz_ - 1));
    keys[i] = Key(c.x(), c.y(), c.z());
    original_[i] = i;
  }
  RadixSortByKey(&keys, &original_, key_bits, &key_tmp_, &index_tmp_);
  cell_key_.clear();
  cell_coords_.clear();
  cell_begin_.clear();

  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  for (int s = 0; s < n; ++s) {
    const Eigen::Vector3f& p = points[original_[s]];
    x_[s] = p.x();
    y_[s] = p.y();
    z_[s] = p.z();
    if (s == 0 || keys[s] != keys[s - 1]) {
      cell_key_.push_back(keys[s]);
      cell_coords_.push_back(CellCoords(p).min(Eigen::Array3i(nx_ - 1, ny_ - 1, nz_ - 1)));
      cell_begin_.push_back(s);
    }
  }
  cell_begin_.push_back(n);
}

void PointGrid::Clear() {
  nx_ = ny_ = nz_ = 0;
  x_.clear();
  y_.clear();
  z_.clear();
  original_.clear();
  cell_key_.clear();
  cell_coords_.clear();
  cell_begin_.assign(1, 0);
  ranges_.clear();
  columns_ = 0;
}

int PointGrid::LowerBound(uint64_t key) const {
  return static_cast<int>(std::lower_bound(cell_key_.begin(), cell_key_.end(), key) - cell_key_.begin());
}

void PointGrid::BuildNeighbourRanges(int reach) {
  const int cells = num_cells();
  const int side = 2 * reach + 1;
  columns_ = side * side;
  ranges_.assign(static_cast<size_t>(cells) * columns_, CellRange{});
  // Two cursors per (dx, dy) column, at the first cell of its range and
  // just past the last. Visiting cells in key order, both bounds only grow,
  // so the cursors only move forward: linear in cells x columns.
  std::vector<int> first_cursor(columns_, 0), end_cursor(columns_, 0);
  for (int c = 0; c < cells; ++c) {
    const int cx = cell_coords_[c].x(), cy = cell_coords_[c].y(), cz = cell_coords_[c].z();
    const int z_lo = std::max(cz - reach, 0), z_hi = std::min(cz + reach, nz_ - 1);
    CellRange* out = &ranges_[static_cast<size_t>(c) * columns_];
    int k = 0;
    for (int dx = -reach; dx <= reach; ++dx) {
      for (int dy = -reach; dy <= reach; ++dy, ++k) {
        const int x = cx + dx, y = cy + dy;
        if (x < 0 || x >= nx_ || y < 0 || y >= ny_) continue;
        const uint64_t first = Key(x, y, z_lo), last = Key(x, y, z_hi);
        int& b = first_cursor[k];
        while (b < cells && cell_key_[b] < first) ++b;
        int& e = end_cursor[k];
        e = std::max(e, b);
        while (e < cells && cell_key_[e] <= last) ++e;
        out[k] = {b, e};
      }
    }
  }
}

}  // namespace uavtrack::detect

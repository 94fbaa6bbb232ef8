#include "lib/detect/floor_map.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace uavtrack::detect {
namespace {

// Columns are numbered within +-2^30 (4,295 km at 4 m); farther points are
// clamped to the edge, where no sensor flies.
constexpr int64_t kColumnLimit = int64_t{1} << 30;

}  // namespace

int64_t FloorMap::ColumnOf(double v) {
  // Rings reach past the clamped edge without leaving the key range.
  const double edge = static_cast<double>(kColumnLimit - kRings);
  const double c = std::floor(v / kColumn);
  if (!(c > -edge)) return -static_cast<int64_t>(edge);  // NaN too
  return static_cast<int64_t>(std::min(c, edge));
}

uint64_t FloorMap::ColumnKey(int64_t x, int64_t y) {
  return (static_cast<uint64_t>(x + kColumnLimit) << 32) | static_cast<uint64_t>(y + kColumnLimit);
}

void FloorMap::Add(const Eigen::Vector3d& p) {
  const auto [it, inserted] =
      lowest_.try_emplace(ColumnKey(ColumnOf(p.x()), ColumnOf(p.y())), static_cast<float>(p.z()));
  if (!inserted) it->second = std::min(it->second, static_cast<float>(p.z()));
}

std::optional<double> FloorMap::FloorUnder(const Eigen::Vector3d& p) const {
  const int64_t cx = ColumnOf(p.x());
  const int64_t cy = ColumnOf(p.y());
  std::optional<double> lowest;
  for (int ring = 0; ring <= kRings && !(ring > kNearRings && lowest); ++ring) {
    for (int64_t dx = -ring; dx <= ring; ++dx) {
      for (int64_t dy = -ring; dy <= ring; ++dy) {
        if (std::max(std::abs(dx), std::abs(dy)) != ring) continue;
        const auto it = lowest_.find(ColumnKey(cx + dx, cy + dy));
        if (it != lowest_.end()) lowest = std::min(lowest.value_or(it->second), static_cast<double>(it->second));
      }
    }
  }
  return lowest;
}

int64_t FloorMap::bytes() const {
  // A flat_hash_map slot is the key-value pair plus one control byte.
  return static_cast<int64_t>(lowest_.capacity() * (sizeof(std::pair<uint64_t, float>) + 1));
}

}  // namespace uavtrack::detect

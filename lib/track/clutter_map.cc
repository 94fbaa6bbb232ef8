#include "lib/track/clutter_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavtrack::track {
namespace {

// 21 bits per axis: +-1M cells, +-4,000 km at 4 m cells.
constexpr int64_t kAxisBits = 21;
constexpr int64_t kAxisOffset = int64_t{1} << (kAxisBits - 1);
constexpr int64_t kAxisMask = (int64_t{1} << kAxisBits) - 1;

}  // namespace

ClutterMap::ClutterMap(const v1::JipdaConfig& config)
    : config_(config),
      keep_(std::exp(-1.0 / config.clutter_memory_steps())),
      cell_volume_(config.clutter_cell() * config.clutter_cell() * config.clutter_cell()) {
  cells_.reserve(static_cast<size_t>(config.max_clutter_cells()));
}

int64_t ClutterMap::Key(const Eigen::Vector3d& position) const {
  int64_t key = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double index = std::floor(position(axis) / config_.clutter_cell());
    const int64_t clamped = static_cast<int64_t>(std::clamp(index, -double(kAxisOffset), double(kAxisOffset - 1)));
    key = key << kAxisBits | ((clamped + kAxisOffset) & kAxisMask);
  }
  return key;
}

double ClutterMap::Decayed(const Cell& cell) const {
  return cell.count * std::pow(keep_, static_cast<double>(steps_ - cell.last_step));
}

double ClutterMap::Density(const Eigen::Vector3d& position) const {
  const auto it = slot_of_.find(Key(position));
  if (it == slot_of_.end() || steps_ == 0) return config_.min_clutter_density();
  // A steady rate rho per step makes the decayed count rho (1 - k^n) / (1 - k)
  // after n steps: the estimate is unbiased from the first step on.
  const double n = static_cast<double>(steps_);
  const double rate = Decayed(cells_[it->second]) * (1.0 - keep_) / (1.0 - std::pow(keep_, n));
  return std::max(config_.min_clutter_density(), rate / cell_volume_);
}

int ClutterMap::Slot(int64_t key) {
  if (const auto it = slot_of_.find(key); it != slot_of_.end()) return it->second;
  int slot = static_cast<int>(cells_.size());
  if (slot < config_.max_clutter_cells()) {
    cells_.emplace_back();
  } else {
    // Full: take over the cell with the least evidence (first on ties).
    slot = 0;
    for (int k = 1; k < static_cast<int>(cells_.size()); ++k) {
      if (cells_[k].rank < cells_[slot].rank) slot = k;
    }
    slot_of_.erase(cells_[slot].key);
  }
  cells_[slot] = Cell{key, 0.0, steps_, -std::numeric_limits<double>::infinity()};
  slot_of_[key] = slot;
  return slot;
}

void ClutterMap::Add(const Eigen::Vector3d& position, double weight) {
  if (!(weight > 0.0)) return;
  Cell& cell = cells_[Slot(Key(position))];
  cell.count = Decayed(cell) + std::min(weight, 1.0);
  cell.last_step = steps_;
  cell.rank = std::log(cell.count) + static_cast<double>(steps_) / config_.clutter_memory_steps();
}

}  // namespace uavtrack::track

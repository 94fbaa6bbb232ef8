// The clutter density lambda(x) of JIPDA, learned online: how many false
// detections per step a place in G yields, per cubic metre.
//
// After the static-scene model, false detections are not uniform: swaying
// vegetation, a building edge or a walker's head return at one place scan
// after scan, while the open sky gives almost none. A constant lambda either
// lets recurring clutter confirm tracks (too low there) or makes a real
// target's single returns worthless (too high elsewhere). So each cubic cell
// of `clutter_cell` metres counts the detections that no track claims
// (fractionally: 1 minus the probability, existence included, that one
// does; a target's own detections count once its track's existence is
// high, a passing clutter track's barely at all), with an
// exponential memory of clutter_memory_steps steps; the density is the
// cell's rate per step over its volume, never below min_clutter_density.
// Bounded: at most max_clutter_cells cells, the one with the smallest count
// forgotten first. Deterministic: cells live in a vector, the hash only maps
// keys to slots.
#ifndef UAVTRACK_TRACK_CLUTTER_MAP_H_
#define UAVTRACK_TRACK_CLUTTER_MAP_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "uavtrack/v1/session_state.pb.h"
#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::track {

class ClutterMap {
 public:
  // `config` must be valid (config::ValidateTrackerConfig).
  explicit ClutterMap(const v1::JipdaConfig& config);

  // lambda at `position` (per m^3 per step) from the steps counted so far.
  double Density(const Eigen::Vector3d& position) const;

  // Counts `weight` (in [0, 1]) unclaimed detection at `position` in the
  // current step.
  void Add(const Eigen::Vector3d& position, double weight);
  // Ends the current step.
  void EndStep() { ++steps_; }

  int cells() const { return static_cast<int>(cells_.size()); }
  int64_t steps() const { return steps_; }

  // The cells in slot order and the step count (tracker_state.cc).
  void SaveState(v1::TrackerState* state) const;
  // InvalidArgument for more cells than max_clutter_cells or a key twice.
  absl::Status RestoreState(const v1::TrackerState& state);

 private:
  struct Cell {
    int64_t key = 0;
    double count = 0.0;    // decayed to last_step
    int64_t last_step = 0;
    // ln(count) + last_step / memory: ordered as the decayed counts are at
    // any later step, so that eviction compares without a power per cell.
    double rank = 0.0;
  };
  int64_t Key(const Eigen::Vector3d& position) const;
  double Decayed(const Cell& cell) const;
  int Slot(int64_t key);  // the key's cell, made (or taken over) if absent

  v1::JipdaConfig config_;
  double keep_;         // per-step memory factor exp(-1 / memory)
  double cell_volume_;
  std::vector<Cell> cells_;
  absl::flat_hash_map<int64_t, int> slot_of_;
  int64_t steps_ = 0;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_CLUTTER_MAP_H_

// The height of the ground under any point around the sensor, from the
// level static surfaces the static-scene map has learned: what a return
// less than a pedestrian's height above it stands on rather than flies.
// Columns of kColumn metres keep the lowest level surface seen in them. The
// floor under a point is the lowest of the columns within kNearRings of its
// own (8 m): under a tree or beside a building, whose crown or roof is the
// lowest level surface of their own columns, the ground around tells the
// height. Where none of those columns has one (beside an upright sensor on
// a mast, whose field of view meets the ground only 20 m away), the search
// goes on out to kRings (24 m).
#ifndef UAVTRACK_DETECT_FLOOR_MAP_H_
#define UAVTRACK_DETECT_FLOOR_MAP_H_

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "absl/container/flat_hash_map.h"
#include "uavtrack/v1/session_state.pb.h"

namespace uavtrack::detect {

class FloorMap {
 public:
  static constexpr double kColumn = 4.0;
  static constexpr int kNearRings = 2;  // 8 m
  static constexpr int kRings = 6;      // 24 m

  // A level static surface at `p` (its mean); coordinates relative to any
  // fixed origin, the same for every call.
  void Add(const Eigen::Vector3d& p);

  // The floor under `p` (see above), if known.
  std::optional<double> FloorUnder(const Eigen::Vector3d& p) const;

  int64_t bytes() const;

  // The columns, by key (detector_state.cc).
  void SaveState(v1::StaticSceneMapState* state) const;
  void RestoreState(const v1::StaticSceneMapState& state);

 private:
  static uint64_t ColumnKey(int64_t x, int64_t y);
  static int64_t ColumnOf(double v);

  absl::flat_hash_map<uint64_t, float> lowest_;
};

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_FLOOR_MAP_H_

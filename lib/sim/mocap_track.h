// A small UAV's real flight, recorded by motion capture: positions in time,
// replayed at any instant so that simulated targets move with real
// accelerations, hovers and turns.
#ifndef UAVTRACK_SIM_MOCAP_TRACK_H_
#define UAVTRACK_SIM_MOCAP_TRACK_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"

namespace uavtrack::sim {

// The longest time a track may span, 2^61 ns (73 years): twice it, the
// period of PositionAtMirrored, still fits int64.
inline constexpr int64_t kMaxMocapSpanNs = int64_t{1} << 61;

class MocapTrack {
 public:
  // Reads a CSV (io/text_file.h: blank and '#' comment lines skipped) whose
  // first line is the header `t_ns,x,y,z` and whose rows are the time in ns
  // and the position in metres. A row with the same time as the previous one
  // is dropped, the first kept: recorders sometimes repeat a timestamp, and
  // replay needs strictly increasing times. NotFound when the file cannot be
  // opened; InvalidArgument "<path>:<line>: ..." for a bad header or row, a
  // time earlier than the previous row's (a clock reset: dropping the rows
  // after it would silently lose the rest of the flight) or more than
  // kMaxMocapSpanNs after the first row's, and InvalidArgument "<path>: ..."
  // when fewer than two rows remain.
  static absl::StatusOr<MocapTrack> Load(const std::string& path);

  int64_t start_ns() const { return t_ns_.front(); }
  int64_t end_ns() const { return t_ns_.back(); }
  int num_samples() const { return static_cast<int>(t_ns_.size()); }

  // Linear interpolation between the two samples around t_ns; OutOfRange
  // outside [start_ns, end_ns].
  absl::StatusOr<Eigen::Vector3d> PositionAt(int64_t t_ns) const;

  // Defined at any time: past the end the recording plays backwards to the
  // start, then forwards again, and so on (likewise before the start). The
  // motion stays continuous however long a scenario runs, where a loop would
  // jump from the landing spot back to the take-off spot.
  Eigen::Vector3d PositionAtMirrored(int64_t t_ns) const;

  // The same flight starting at `new_start_ns` and displaced by `offset`:
  // flights recorded at different times and places, brought into one
  // scenario. InvalidArgument when its end would pass the largest int64 time.
  absl::StatusOr<MocapTrack> StartingAt(int64_t new_start_ns,
                                        const Eigen::Vector3d& offset) const;

 private:
  MocapTrack(std::vector<int64_t> t_ns, std::vector<Eigen::Vector3d> positions)
      : t_ns_(std::move(t_ns)), positions_(std::move(positions)) {}

  // t_ns within [start_ns, end_ns].
  Eigen::Vector3d Interpolate(int64_t t_ns) const;

  // Strictly increasing, at least two, spanning at most kMaxMocapSpanNs.
  std::vector<int64_t> t_ns_;
  std::vector<Eigen::Vector3d> positions_;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_MOCAP_TRACK_H_

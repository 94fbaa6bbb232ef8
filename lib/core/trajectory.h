// A time-stamped sequence of ego poses, queried at arbitrary scan times.
#ifndef UAVTRACK_CORE_TRAJECTORY_H_
#define UAVTRACK_CORE_TRAJECTORY_H_

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lib/core/pose.h"

namespace uavtrack {

struct StampedPose {
  int64_t t_ns = 0;
  Pose pose;
};

// Poses in strictly increasing time. Pose logs and LiDAR frames are rarely
// stamped at the same instants, so At() interpolates between the two poses
// around the query time, and refuses to invent a pose across a gap longer
// than `max_gap_ns` (a dropped pose stream, not a slightly late pose).
class Trajectory {
 public:
  // Default: half a second, five frames at 10 Hz, longer than any jitter
  // between a pose stream and its LiDAR but shorter than a real outage.
  static constexpr int64_t kDefaultMaxGapNs = 500'000'000;

  // InvalidArgument if the times are not strictly increasing or a pose fails
  // CheckPose (kept as given, not normalised); the message gives the index of the offending pose.
  static absl::StatusOr<Trajectory> Create(std::vector<StampedPose> poses,
                                           int64_t max_gap_ns = kDefaultMaxGapNs);

  // The pose at t_ns: interpolated inside the trajectory when the two poses
  // around t_ns are at most max_gap apart; the end pose when t_ns lies outside
  // the trajectory by at most max_gap. OutOfRange otherwise.
  absl::StatusOr<Pose> At(int64_t t_ns) const;

  const std::vector<StampedPose>& poses() const { return poses_; }
  bool empty() const { return poses_.empty(); }

 private:
  Trajectory(std::vector<StampedPose> poses, int64_t max_gap_ns)
      : poses_(std::move(poses)), max_gap_ns_(max_gap_ns) {}

  std::vector<StampedPose> poses_;
  int64_t max_gap_ns_;
};

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_TRAJECTORY_H_

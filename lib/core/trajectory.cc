#include "lib/core/trajectory.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"

namespace uavtrack {

absl::StatusOr<Trajectory> Trajectory::Create(std::vector<StampedPose> poses,
                                              int64_t max_gap_ns) {
  for (size_t i = 0; i < poses.size(); ++i) {
    if (absl::Status valid = CheckPose(poses[i].pose); !valid.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("pose ", i, ": ", valid.message()));
    }
    if (i > 0 && poses[i].t_ns <= poses[i - 1].t_ns) {
      return absl::InvalidArgumentError(
          absl::StrCat("pose ", i, ": time ", poses[i].t_ns,
                       " ns is not after the previous pose's ",
                       poses[i - 1].t_ns, " ns"));
    }
  }
  return Trajectory(std::move(poses), max_gap_ns);
}

namespace {

// b - a for b >= a, exact for any two int64 values (unsigned arithmetic
// wraps where signed would overflow).
uint64_t Gap(int64_t a, int64_t b) { return static_cast<uint64_t>(b) - static_cast<uint64_t>(a); }

}  // namespace

absl::StatusOr<Pose> Trajectory::At(int64_t t_ns) const {
  if (poses_.empty()) {
    return absl::OutOfRangeError("no ego poses");
  }
  const auto after = std::lower_bound(
      poses_.begin(), poses_.end(), t_ns,
      [](const StampedPose& p, int64_t t) { return p.t_ns < t; });
  if (after != poses_.end() && after->t_ns == t_ns) return after->pose;

  const uint64_t max_gap = static_cast<uint64_t>(std::max<int64_t>(max_gap_ns_, 0));
  auto too_far = [&](uint64_t gap) {
    return absl::OutOfRangeError(absl::StrCat(
        "no ego pose near t = ", t_ns, " ns: the nearest poses are ", gap,
        " ns apart, more than the allowed ", max_gap_ns_, " ns"));
  };
  if (after == poses_.begin()) {
    const uint64_t gap = Gap(t_ns, after->t_ns);
    if (gap > max_gap) return too_far(gap);
    return after->pose;
  }
  const auto before = std::prev(after);
  if (after == poses_.end()) {
    const uint64_t gap = Gap(before->t_ns, t_ns);
    if (gap > max_gap) return too_far(gap);
    return before->pose;
  }
  const uint64_t gap = Gap(before->t_ns, after->t_ns);
  if (gap > max_gap) return too_far(gap);
  const double w = static_cast<double>(Gap(before->t_ns, t_ns)) / static_cast<double>(gap);
  return InterpolatePose(before->pose, after->pose, w);
}

}  // namespace uavtrack

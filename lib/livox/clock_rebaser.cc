#include "lib/livox/clock_rebaser.h"

#include <limits>

#include "absl/strings/str_cat.h"

namespace uavtrack::livox {

const char* ClockStepName(ClockStep step) {
  switch (step) {
    case ClockStep::kFirst:
      return "first";
    case ClockStep::kContinuous:
      return "continuous";
    case ClockStep::kBack:
      return "back";
    case ClockStep::kForward:
      return "forward";
  }
  return "unknown";
}

absl::StatusOr<ClockRebaser> ClockRebaser::Create(ClockRebaserOptions options) {
  if (options.frame_ns < 1) {
    return absl::InvalidArgumentError(absl::StrCat("clock rebaser: frame_ns ", options.frame_ns, " must be >= 1"));
  }
  if (options.max_gap_ns < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("clock rebaser: max_gap_ns ", options.max_gap_ns, " must not be negative"));
  }
  return ClockRebaser(options);
}

absl::StatusOr<RebasedTime> ClockRebaser::Rebase(int64_t raw_ns) {
  if (raw_ns < 0) return absl::InvalidArgumentError(absl::StrCat("clock rebaser: sensor time ", raw_ns, " ns < 0"));
  if (!started_) {
    started_ = true;
    last_raw_ = last_out_ = raw_ns;
    return RebasedTime{raw_ns, ClockStep::kFirst};
  }
  // Both times are >= 0: their difference fits int64.
  const int64_t step = raw_ns - last_raw_;
  // frame_ns + max_gap_ns in unsigned arithmetic: the options may be large.
  const uint64_t max_step = static_cast<uint64_t>(options_.frame_ns) + static_cast<uint64_t>(options_.max_gap_ns);
  ClockStep kind = ClockStep::kContinuous;
  int64_t advance = step;
  if (step <= 0) {
    kind = ClockStep::kBack;
    advance = options_.frame_ns;
  } else if (static_cast<uint64_t>(step) > max_step) {
    kind = ClockStep::kForward;
    advance = options_.frame_ns;
  }
  if (last_out_ > std::numeric_limits<int64_t>::max() - advance) {
    return absl::OutOfRangeError(absl::StrCat("clock rebaser: sensor time ", raw_ns, " ns would be sent after ",
                                              last_out_, " + ", advance, " ns, past the largest int64"));
  }
  last_raw_ = raw_ns;
  last_out_ += advance;
  if (kind == ClockStep::kBack) ++back_jumps_;
  if (kind == ClockStep::kForward) ++forward_jumps_;
  return RebasedTime{last_out_, kind};
}

}  // namespace uavtrack::livox

// Keeps a sensor's scan times increasing across clock jumps. A Mid-360 that
// reboots starts its timestamps over (time_type 0 counts from power-on;
// docs/livox-mid360.md §5), and one whose PTP or GPS sync locks or is reset
// jumps far forward; the server refuses a scan not later than its sensor's
// previous one, and a tracker fed a jump of hours would drop every track.
//
// The rule (docs/livox-mid360.md §5.1): scan times are taken as they are
// until the clock jumps; a time not later than the previous one (back), or
// more than frame_ns + max_gap_ns after it (far forward), starts a new epoch,
// whose first scan is placed one frame_ns after the previous output; within
// an epoch the sensor's own spacing is kept. A forward step up to
// frame_ns + max_gap_ns is a real gap (lost packets, a pause) and is kept.
// Pure: no clock, no I/O.
#ifndef UAVTRACK_LIVOX_CLOCK_REBASER_H_
#define UAVTRACK_LIVOX_CLOCK_REBASER_H_

#include <cstdint>

#include "absl/status/statusor.h"

namespace uavtrack::livox {

struct ClockRebaserOptions {
  int64_t frame_ns = 100'000'000;       // the expected scan period
  int64_t max_gap_ns = 10'000'000'000;  // forward steps up to frame_ns + this are kept as gaps
};

enum class ClockStep {
  kFirst,       // the first scan: taken as it is
  kContinuous,  // same epoch: the sensor's spacing kept
  kBack,        // not later than the previous scan (a reboot): new epoch
  kForward,     // more than frame_ns + max_gap_ns ahead: new epoch
};
const char* ClockStepName(ClockStep step);

struct RebasedTime {
  int64_t t_ns = 0;  // the time to send
  ClockStep step = ClockStep::kFirst;
};

class ClockRebaser {
 public:
  // InvalidArgument when frame_ns < 1 or max_gap_ns < 0.
  static absl::StatusOr<ClockRebaser> Create(ClockRebaserOptions options);

  // The output time of a scan whose sensor time is raw_ns (>= 0).
  // InvalidArgument for a negative raw_ns; OutOfRange when the output would
  // pass the largest int64 (nothing is changed then).
  absl::StatusOr<RebasedTime> Rebase(int64_t raw_ns);

  // The sensor time of the previous scan (0 before the first).
  int64_t last_raw_ns() const { return last_raw_; }
  int64_t back_jumps() const { return back_jumps_; }
  int64_t forward_jumps() const { return forward_jumps_; }
  // Output minus sensor time of the current epoch (0 until the first jump).
  int64_t offset_ns() const { return last_out_ - last_raw_; }

 private:
  explicit ClockRebaser(ClockRebaserOptions options) : options_(options) {}

  ClockRebaserOptions options_;
  bool started_ = false;
  int64_t last_raw_ = 0;
  int64_t last_out_ = 0;
  int64_t back_jumps_ = 0;
  int64_t forward_jumps_ = 0;
};

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_CLOCK_REBASER_H_

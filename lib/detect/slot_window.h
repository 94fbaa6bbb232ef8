// Which of the last 64 time slots of 100 ms something happened in: a cell of
// the static-scene map keeps one for the scans that hit it. Windows of
// neighbouring cells OR together, so that a place hit a little in each of
// its cells is seen as hit as a whole.
#ifndef UAVTRACK_DETECT_SLOT_WINDOW_H_
#define UAVTRACK_DETECT_SLOT_WINDOW_H_

#include <cstdint>

#include "absl/numeric/bits.h"

namespace uavtrack::detect {

class SlotWindow {
 public:
  SlotWindow() = default;
  // A window as bits() and slot() gave it (a checkpoint's).
  SlotWindow(uint64_t bits, int64_t slot) : bits_(bits), slot_(slot) {}
  // One slot: a 10 Hz sensor's scan period. 64 of them make the window.
  static constexpr int64_t kSlotNs = 100'000'000;
  static constexpr int kSlots = 64;

  static int64_t SlotOf(int64_t t_ns) { return t_ns >= 0 ? t_ns / kSlotNs : -((-t_ns - 1) / kSlotNs) - 1; }

  // Marks `slot` (not earlier than the last slot marked).
  void Mark(int64_t slot) {
    bits_ = At(slot) | 1;
    slot_ = slot;
  }

  // The window as seen from `slot` (not earlier than the last marked): bit
  // i set when slot - i was marked.
  uint64_t At(int64_t slot) const {
    const int64_t shift = slot - slot_;
    if (shift <= 0) return bits_;
    return shift >= kSlots ? 0 : bits_ << shift;
  }

  // How many slots of `bits` are marked, and how far back the oldest is (-1
  // when none).
  static int Count(uint64_t bits) { return absl::popcount(bits); }
  static int OldestAge(uint64_t bits) { return bits == 0 ? -1 : kSlots - 1 - absl::countl_zero(bits); }

  // The window as stored: bit i for slot() - i.
  uint64_t bits() const { return bits_; }
  int64_t slot() const { return slot_; }

 private:
  uint64_t bits_ = 0;
  int64_t slot_ = 0;
};

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_SLOT_WINDOW_H_

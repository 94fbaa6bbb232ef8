#include "lib/livox/clock_rebaser.h"

#include <cstdint>
#include <limits>
#include <vector>

#include "gtest/gtest.h"

namespace uavtrack::livox {
namespace {

constexpr int64_t kFrame = 100'000'000;
constexpr int64_t kSecond = 1'000'000'000;

ClockRebaser MakeRebaser(int64_t max_gap_ns = 10 * kSecond) {
  absl::StatusOr<ClockRebaser> r = ClockRebaser::Create({kFrame, max_gap_ns});
  EXPECT_TRUE(r.ok()) << r.status();
  return *std::move(r);
}

// The output times of a sequence of sensor times.
std::vector<int64_t> RebaseAll(ClockRebaser& r, const std::vector<int64_t>& raw) {
  std::vector<int64_t> out;
  for (int64_t t : raw) {
    absl::StatusOr<RebasedTime> got = r.Rebase(t);
    EXPECT_TRUE(got.ok()) << got.status();
    out.push_back(got.ok() ? got->t_ns : -1);
  }
  return out;
}

TEST(ClockRebaserTest, RefusesBadOptionsAndNegativeTimes) {
  EXPECT_FALSE(ClockRebaser::Create({0, kSecond}).ok());
  EXPECT_FALSE(ClockRebaser::Create({kFrame, -1}).ok());
  ClockRebaser r = MakeRebaser();
  EXPECT_EQ(r.Rebase(-5).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ClockRebaserTest, AStreamWithoutJumpsIsTakenAsItIs) {
  ClockRebaser r = MakeRebaser();
  const std::vector<int64_t> raw = {50 * kSecond, 50 * kSecond + kFrame, 50 * kSecond + 2 * kFrame};
  EXPECT_EQ(RebaseAll(r, raw), raw);
  EXPECT_EQ(r.back_jumps(), 0);
  EXPECT_EQ(r.forward_jumps(), 0);
  EXPECT_EQ(r.offset_ns(), 0);
}

TEST(ClockRebaserTest, ARebootToZeroGoesOnOneFrameAfterThePrevious) {
  ClockRebaser r = MakeRebaser();
  const int64_t t0 = 3600 * kSecond;
  // The sensor ran an hour, rebooted, and counts from (about) zero again.
  const std::vector<int64_t> raw = {t0, t0 + kFrame, t0 + 2 * kFrame, 0, kFrame, 2 * kFrame + 3};
  const std::vector<int64_t> want = {
      t0, t0 + kFrame, t0 + 2 * kFrame, t0 + 3 * kFrame, t0 + 4 * kFrame, t0 + 5 * kFrame + 3};
  EXPECT_EQ(RebaseAll(r, raw), want);
  EXPECT_EQ(r.back_jumps(), 1);
  EXPECT_EQ(r.forward_jumps(), 0);
  EXPECT_EQ(r.offset_ns(), t0 + 3 * kFrame);
  EXPECT_EQ(r.last_raw_ns(), 2 * kFrame + 3);
}

TEST(ClockRebaserTest, TheStepKindIsSaid) {
  ClockRebaser r = MakeRebaser();
  EXPECT_EQ(r.Rebase(kSecond)->step, ClockStep::kFirst);
  EXPECT_EQ(r.Rebase(kSecond + kFrame)->step, ClockStep::kContinuous);
  EXPECT_EQ(r.Rebase(kSecond + kFrame)->step, ClockStep::kBack);  // the same time again is not later
  EXPECT_EQ(r.Rebase(kSecond + kFrame + 11 * kSecond)->step, ClockStep::kForward);
  EXPECT_STREQ(ClockStepName(ClockStep::kBack), "back");
}

TEST(ClockRebaserTest, AFarJumpForwardIsRebasedAndAGapWithinTheThresholdKept) {
  ClockRebaser r = MakeRebaser();
  const int64_t t0 = 20 * kSecond;
  // A gap of exactly frame + 10 s is kept; 1 ns more is a jump (PTP locking
  // onto a clock decades ahead, say).
  const int64_t gap = kFrame + 10 * kSecond;
  const int64_t ptp = int64_t{1'700'000'000} * kSecond;
  const std::vector<int64_t> raw = {t0, t0 + gap, t0 + 2 * gap + 1, ptp, ptp + kFrame};
  const std::vector<int64_t> want = {t0, t0 + gap, t0 + gap + kFrame, t0 + gap + 2 * kFrame, t0 + gap + 3 * kFrame};
  EXPECT_EQ(RebaseAll(r, raw), want);
  EXPECT_EQ(r.forward_jumps(), 2);
  EXPECT_EQ(r.back_jumps(), 0);
}

TEST(ClockRebaserTest, JitterAndShortGapsAreNotJumps) {
  ClockRebaser r = MakeRebaser();
  // Frame times that wobble around the period by up to 5 ms, a missing
  // frame, a 3 s pause: the sensor's own spacing is kept throughout.
  std::vector<int64_t> raw = {kSecond};
  for (int64_t step : {kFrame - 5'000'000, kFrame + 5'000'000, 2 * kFrame, kFrame + 1, 3 * kSecond, int64_t{1}}) {
    raw.push_back(raw.back() + step);
  }
  EXPECT_EQ(RebaseAll(r, raw), raw);
  EXPECT_EQ(r.back_jumps(), 0);
  EXPECT_EQ(r.forward_jumps(), 0);
}

TEST(ClockRebaserTest, SeveralResetsKeepTheOutputIncreasingAndContinuous) {
  ClockRebaser r = MakeRebaser();
  // Five epochs of ten frames each, every one starting at a random-looking
  // small time (the sensor rebooting again and again), against a counter.
  int64_t expected = 7 * kSecond;
  int64_t previous = -1;
  for (int epoch = 0; epoch < 5; ++epoch) {
    const int64_t start = (epoch == 0 ? 7 * kSecond : (epoch * 37 % 11) * kFrame);
    for (int k = 0; k < 10; ++k) {
      absl::StatusOr<RebasedTime> got = r.Rebase(start + k * kFrame);
      ASSERT_TRUE(got.ok());
      EXPECT_EQ(got->t_ns, expected) << "epoch " << epoch << " frame " << k;
      EXPECT_GT(got->t_ns, previous);
      EXPECT_EQ(got->step, k > 0 ? ClockStep::kContinuous : (epoch == 0 ? ClockStep::kFirst : ClockStep::kBack));
      previous = got->t_ns;
      expected += kFrame;
    }
  }
  EXPECT_EQ(r.back_jumps(), 4);
}

TEST(ClockRebaserTest, AnOutputPastInt64IsRefusedAndChangesNothing) {
  ClockRebaser r = MakeRebaser();
  const int64_t top = std::numeric_limits<int64_t>::max() - kFrame / 2;
  ASSERT_TRUE(r.Rebase(top).ok());
  const absl::StatusOr<RebasedTime> back = r.Rebase(0);  // would be top + one frame
  EXPECT_EQ(back.status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(r.back_jumps(), 0);
  EXPECT_EQ(r.last_raw_ns(), top);
  EXPECT_EQ(r.Rebase(top + 1)->t_ns, top + 1);
}

}  // namespace
}  // namespace uavtrack::livox

#include "lib/sim/benchmark_frame.h"

#include <cmath>
#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::sim {
namespace {

using testing_util::StatusIs;

TEST(BenchmarkFrameTest, NearlyEveryBeamReturnsAndTheTargetsAreSparse) {
  const auto frame = MakeBenchmarkFrame(1);
  ASSERT_TRUE(frame.ok()) << frame.status();
  EXPECT_GT(frame->scan.points.size(), 19000u);
  EXPECT_LE(frame->scan.points.size(), 20000u);
  ASSERT_EQ(frame->truth.size(), 5u);
  ASSERT_EQ(frame->returns_per_target.size(), 5u);
  int target_returns = 0;
  int missed = 0;
  for (size_t i = 0; i < frame->truth.size(); ++i) {
    const TargetTruth& truth = frame->truth[i];
    EXPECT_TRUE(truth.visible) << truth.target_id;
    // benchmark_frame.h: 12.4-24.9 m away.
    const double range = (truth.position - frame->sensor_pose.position).norm();
    EXPECT_GT(range, 12.3);
    EXPECT_LT(range, 25.0);
    EXPECT_LE(frame->returns_per_target[i], 4);
    target_returns += frame->returns_per_target[i];
    missed += frame->returns_per_target[i] == 0;
  }
  // Measured: 3, 2, 2, 0 and 1 (8 in all); a band, as the standard library
  // may change what the pattern and the noise give.
  EXPECT_GE(target_returns, 6);
  EXPECT_LE(target_returns, 10);
  EXPECT_LE(missed, 1);
}

TEST(BenchmarkFrameTest, TheSeedDrivesOnlyTheNoise) {
  const auto a = MakeBenchmarkFrame(1);
  const auto b = MakeBenchmarkFrame(1);
  const auto c = MakeBenchmarkFrame(2);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->scan.points.size(), b->scan.points.size());
  ASSERT_EQ(a->scan.points.size(), c->scan.points.size());
  int differ = 0;
  for (size_t i = 0; i < a->scan.points.size(); ++i) {
    ASSERT_EQ(a->scan.points[i].x, b->scan.points[i].x);
    ASSERT_EQ(a->scan.points[i].y, b->scan.points[i].y);
    ASSERT_EQ(a->scan.points[i].z, b->scan.points[i].z);
    differ += a->scan.points[i].x != c->scan.points[i].x;
  }
  // Every return has its own noise draw.
  EXPECT_GT(differ, static_cast<int>(a->scan.points.size()) * 9 / 10);
  EXPECT_EQ(a->returns_per_target, c->returns_per_target);
}

TEST(BenchmarkFrameTest, RejectsAnObserverNotAboveTheGround) {
  for (const double height : {0.0, -3.0, std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::infinity()}) {
    EXPECT_THAT(MakeBenchmarkFrame(1, height),
                StatusIs(absl::StatusCode::kInvalidArgument, "observer_height_m = "))
        << height;
  }
  EXPECT_TRUE(MakeBenchmarkFrame(1, 10.0).ok());
}

}  // namespace
}  // namespace uavtrack::sim

#include "lib/sim/benchmark_frame.h"

#include "gtest/gtest.h"

namespace uavtrack::sim {
namespace {

TEST(BenchmarkFrameTest, NearlyEveryBeamReturnsAndTheTargetsAreSparse) {
  const auto frame = MakeBenchmarkFrame(1);
  ASSERT_TRUE(frame.ok()) << frame.status();
  EXPECT_GT(frame->scan.points.size(), 19000u);
  EXPECT_LE(frame->scan.points.size(), 20000u);
  ASSERT_EQ(frame->truth.size(), 5u);
  ASSERT_EQ(frame->returns_per_target.size(), 5u);
  int target_returns = 0;
  for (size_t i = 0; i < frame->truth.size(); ++i) {
    const TargetTruth& truth = frame->truth[i];
    EXPECT_TRUE(truth.visible) << truth.target_id;
    const double range = (truth.position - frame->sensor_pose.position).norm();
    EXPECT_GT(range, 8.0);
    EXPECT_LT(range, 25.0);
    EXPECT_LE(frame->returns_per_target[i], 10);
    target_returns += frame->returns_per_target[i];
  }
  EXPECT_GT(target_returns, 0);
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
    differ += a->scan.points[i].x != c->scan.points[i].x;
  }
  EXPECT_GT(differ, 0);
  EXPECT_EQ(a->returns_per_target, c->returns_per_target);
}

}  // namespace
}  // namespace uavtrack::sim

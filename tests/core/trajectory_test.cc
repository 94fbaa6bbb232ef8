#include "lib/core/trajectory.h"

#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;

constexpr int64_t kMs = 1'000'000;

StampedPose At(int64_t t_ns, double x) {
  StampedPose p;
  p.t_ns = t_ns;
  p.pose.position = {x, 0, 0};
  return p;
}

TEST(TrajectoryTest, ExactTimesReturnTheirPose) {
  auto t = Trajectory::Create({At(0, 0), At(100 * kMs, 1), At(200 * kMs, 2)});
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->At(100 * kMs)->position.x(), 1);
}

TEST(TrajectoryTest, InterpolatesBetweenPoses) {
  auto t = Trajectory::Create({At(0, 0), At(100 * kMs, 1)});
  ASSERT_TRUE(t.ok());
  EXPECT_NEAR(t->At(25 * kMs)->position.x(), 0.25, 1e-12);
}

TEST(TrajectoryTest, UsesTheEndPoseJustOutsideTheTrajectory) {
  auto t = Trajectory::Create({At(100 * kMs, 1), At(200 * kMs, 2)}, 50 * kMs);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->At(60 * kMs)->position.x(), 1);
  EXPECT_EQ(t->At(240 * kMs)->position.x(), 2);
  EXPECT_EQ(t->At(40 * kMs).status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(t->At(260 * kMs).status().code(), absl::StatusCode::kOutOfRange);
}

TEST(TrajectoryTest, RefusesToInterpolateAcrossAGap) {
  auto t = Trajectory::Create({At(0, 0), At(2000 * kMs, 1)}, 500 * kMs);
  ASSERT_TRUE(t.ok());
  const auto p = t->At(1000 * kMs);
  EXPECT_EQ(p.status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(p.status().message(), HasSubstr("no ego pose near"));
}

TEST(TrajectoryTest, RejectsNonIncreasingTimesAndBadPoses) {
  auto same = Trajectory::Create({At(0, 0), At(0, 1)});
  EXPECT_EQ(same.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(same.status().message(), HasSubstr("pose 1"));
  StampedPose bad = At(100, 0);
  bad.pose.orientation = Eigen::Quaterniond(3, 0, 0, 0);
  auto non_unit = Trajectory::Create({At(0, 0), bad});
  EXPECT_THAT(non_unit.status().message(), HasSubstr("pose 1: pose quaternion is not unit"));
}

TEST(TrajectoryTest, ExtremeTimesDoNotOverflowTheGapTest) {
  auto t = Trajectory::Create({At(-9'000'000'000'000'000'000, 0), At(9'000'000'000'000'000'000, 1)});
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->At(0).status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(t->At(std::numeric_limits<int64_t>::min()).status().code(), absl::StatusCode::kOutOfRange);
}

TEST(TrajectoryTest, EmptyTrajectoryHasNoPose) {
  auto t = Trajectory::Create({});
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->At(0).status().code(), absl::StatusCode::kOutOfRange);
}

}  // namespace
}  // namespace uavtrack

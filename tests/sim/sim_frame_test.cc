#include "lib/sim/sim_frame.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/sim/test_targets.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::sim {
namespace {

using testing_util::IsOk;
using testing_util::StatusIs;

constexpr int64_t kFrameNs = 5'000'000'000;

LidarModel LidarWithMinRange(double min_range_m = 0.1) {
  LidarOptions options;
  options.min_range_m = min_range_m;
  return *LidarModel::Create(options);
}

TEST(SimFrameTest, CarriesTheScanThePoseAndEachTargetsTruth) {
  // One target in plain view 8 m ahead, one hidden behind a wall.
  const auto scene = Scene::Create(
      {Box{{12, 5, 0}, {0.2, 2, 2}, Eigen::Quaterniond::Identity(), 0.5}},
      {QuadrotorAt(7, {8, 0, 0}), QuadrotorAt(9, {15, 5, 0})});
  ASSERT_THAT(scene, IsOk());
  Pose sensor;
  sensor.position = {0, 1, 0};
  LidarModel lidar = LidarWithMinRange();
  const auto frame = RenderFrame(*scene, sensor, kFrameNs, lidar);
  ASSERT_THAT(frame, IsOk());
  EXPECT_EQ(frame->scan.t_ns, kFrameNs);
  EXPECT_EQ(frame->sensor_pose.position, sensor.position);
  ASSERT_EQ(frame->truth.size(), 2u);
  ASSERT_EQ(frame->returns_per_target.size(), 2u);
  EXPECT_EQ(frame->truth[0].target_id, 7);
  EXPECT_EQ(frame->truth[0].t_ns, kFrameNs);
  EXPECT_EQ(frame->truth[0].position, Eigen::Vector3d(8, 0, 0));
  EXPECT_TRUE(frame->truth[0].visible);
  EXPECT_EQ(frame->truth[1].target_id, 9);
  EXPECT_FALSE(frame->truth[1].visible);
  EXPECT_EQ(frame->returns_per_target[1], 0);
}

TEST(SimFrameTest, TruthUsesTheLidarsBlindZone) {
  // A target 0.5 m from the sensor: visible past a 0.1 m blind zone, not
  // inside a 1 m one; at the sensor itself never.
  const auto near = Scene::Create({}, {QuadrotorAt(1, {0.5, 0, 0})});
  const auto at = Scene::Create({}, {QuadrotorAt(1, {0, 0, 0})});
  ASSERT_THAT(near, IsOk());
  ASSERT_THAT(at, IsOk());
  LidarModel short_blind = LidarWithMinRange(0.1);
  LidarModel long_blind = LidarWithMinRange(1.0);
  EXPECT_TRUE(RenderFrame(*near, Pose(), kFrameNs, short_blind)->truth[0].visible);
  EXPECT_FALSE(RenderFrame(*near, Pose(), kFrameNs, long_blind)->truth[0].visible);
  EXPECT_FALSE(RenderFrame(*at, Pose(), kFrameNs, short_blind)->truth[0].visible);
}

TEST(SimFrameTest, RejectsABadPoseAndNormalisesANearlyUnitOne) {
  const auto scene = Scene::Create({}, {QuadrotorAt(1, {8, 0, 0})});
  ASSERT_THAT(scene, IsOk());
  LidarModel lidar = LidarWithMinRange();
  Pose stretched;
  stretched.orientation.coeffs() *= 1.01;
  EXPECT_THAT(RenderFrame(*scene, stretched, kFrameNs, lidar),
              StatusIs(absl::StatusCode::kInvalidArgument, "sensor pose quaternion is not unit"));
  Pose loose;
  loose.orientation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
  loose.orientation.coeffs() *= 1.0009;
  const auto frame = RenderFrame(*scene, loose, kFrameNs, lidar);
  ASSERT_THAT(frame, IsOk());
  EXPECT_NEAR(frame->sensor_pose.orientation.norm(), 1.0, 1e-15);
  EXPECT_TRUE(frame->sensor_pose.orientation.isApprox(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ())), 1e-15));
}

}  // namespace
}  // namespace uavtrack::sim

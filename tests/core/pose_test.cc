#include "lib/core/pose.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;

TEST(PoseTest, ToGlobalRotatesThenTranslates) {
  Pose p;
  p.position = {1, 2, 3};
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(p.ToGlobal({1, 0, 0}).isApprox(Eigen::Vector3d(1, 3, 3)));
}

TEST(ValidatePoseTest, AcceptsNearlyUnitQuaternionsAndNormalisesThem) {
  Pose p;
  p.orientation = Eigen::Quaterniond(1.0004, 0, 0, 0);
  auto v = ValidatePose(p);
  ASSERT_TRUE(v.ok());
  EXPECT_NEAR(v->orientation.norm(), 1.0, 1e-15);
}

TEST(ValidatePoseTest, RejectsNonUnitNanAndInfinitePoses) {
  Pose non_unit;
  non_unit.orientation = Eigen::Quaterniond(1.01, 0, 0, 0);
  EXPECT_THAT(ValidatePose(non_unit).status().message(), HasSubstr("not unit"));
  Pose zero;
  zero.orientation = Eigen::Quaterniond(0, 0, 0, 0);
  EXPECT_EQ(ValidatePose(zero).status().code(), absl::StatusCode::kInvalidArgument);
  Pose nan_q;
  nan_q.orientation = Eigen::Quaterniond(1, std::nan(""), 0, 0);
  EXPECT_THAT(ValidatePose(nan_q).status().message(), HasSubstr("quaternion is not finite"));
  Pose inf_p;
  inf_p.position.y() = INFINITY;
  EXPECT_THAT(ValidatePose(inf_p).status().message(), HasSubstr("position is not finite"));
}

TEST(InterpolatePoseTest, LinearPositionAndSlerpOrientation) {
  Pose a, b;
  b.position = {10, 0, 0};
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Pose mid = InterpolatePose(a, b, 0.5);
  EXPECT_TRUE(mid.position.isApprox(Eigen::Vector3d(5, 0, 0)));
  EXPECT_NEAR(mid.orientation.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-12);
}

}  // namespace
}  // namespace uavtrack

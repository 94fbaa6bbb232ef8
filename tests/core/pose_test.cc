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

TEST(ComposePosesTest, AgreesWithTheProductOfHomogeneousMatrices) {
  Pose b_in_a;
  b_in_a.position = {1, -2, 0.5};
  b_in_a.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  Pose c_in_b;
  c_in_b.position = {0.3, 0.1, -4};
  c_in_b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(-1.2, Eigen::Vector3d(0, 1, 1).normalized()));
  auto matrix = [](const Pose& p) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = p.orientation.toRotationMatrix();
    m.topRightCorner<3, 1>() = p.position;
    return m;
  };
  const Eigen::Matrix4d expected = matrix(b_in_a) * matrix(c_in_b);
  EXPECT_TRUE(matrix(ComposePoses(b_in_a, c_in_b)).isApprox(expected, 1e-12));
  // A point of C lands where the two steps put it.
  const Eigen::Vector3d p_c(2, 3, 4);
  EXPECT_TRUE(ComposePoses(b_in_a, c_in_b).ToGlobal(p_c).isApprox(b_in_a.ToGlobal(c_in_b.ToGlobal(p_c)), 1e-12));
}

}  // namespace
}  // namespace uavtrack

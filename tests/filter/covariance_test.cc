#include "lib/filter/covariance.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include "lib/filter/gaussian_state.h"

namespace uavtrack::filter {
namespace {

double MinEigenvalue(const Eigen::MatrixXd& symmetric) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric).eigenvalues().minCoeff();
}

TEST(ConditionCovarianceTest, SymmetrisesAnAsymmetricPositiveDefiniteMatrix) {
  Eigen::Matrix3d m;
  m << 4.0, 1.0, 0.2,  //
      0.6, 3.0, -0.1,  //
      0.0, 0.3, 2.0;
  const Eigen::Matrix3d expected = 0.5 * (m + m.transpose());
  bool repaired = true;
  ASSERT_TRUE(ConditionCovariance(m, &repaired).ok());
  EXPECT_FALSE(repaired);
  EXPECT_TRUE(m.isApprox(expected, 1e-15));
  EXPECT_EQ(m, m.transpose());
}

TEST(ConditionCovarianceTest, LeavesAGoodCovarianceBitForBitUnchanged) {
  // A realistic 6x6 state covariance: correlated position and velocity.
  Matrix6d p = Matrix6d::Zero();
  p.topLeftCorner<3, 3>() = 0.02 * Eigen::Matrix3d::Identity();
  p.bottomRightCorner<3, 3>() = 0.5 * Eigen::Matrix3d::Identity();
  p.topRightCorner<3, 3>() = 0.05 * Eigen::Matrix3d::Identity();
  p.bottomLeftCorner<3, 3>() = 0.05 * Eigen::Matrix3d::Identity();
  p(0, 1) = p(1, 0) = 0.004;
  const Matrix6d original = p;
  bool repaired = true;
  ASSERT_TRUE(ConditionCovariance(p, &repaired).ok());
  EXPECT_FALSE(repaired);
  EXPECT_EQ(p, original);
}

TEST(ConditionCovarianceTest, RepairsAnIndefiniteMatrixKeepingTheGoodEigenvalues) {
  // Eigenvalues 3, 2, -1 in a rotated basis.
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  const Eigen::Matrix3d m0 =
      rotation * Eigen::Vector3d(3.0, 2.0, -1.0).asDiagonal() * rotation.transpose();
  Eigen::Matrix3d m = m0;
  ASSERT_FALSE(Eigen::LLT<Eigen::Matrix3d>(m).info() == Eigen::Success);
  bool repaired = false;
  ASSERT_TRUE(ConditionCovariance(m, &repaired).ok());
  EXPECT_TRUE(repaired);
  EXPECT_EQ(m, m.transpose());
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(m).info(), Eigen::Success);
  EXPECT_GE(MinEigenvalue(m), 0.999 * kMinCovarianceEigenvalue);
  // The repair is the spectral clamp: eigenvalues 3 and 2 stay, -1 becomes
  // the floor, the eigenvectors stay.
  const Eigen::Matrix3d expected =
      rotation * Eigen::Vector3d(3.0, 2.0, kMinCovarianceEigenvalue).asDiagonal() *
      rotation.transpose();
  EXPECT_TRUE(m.isApprox(expected, 1e-12)) << m << "\nvs\n" << expected;
}

TEST(ConditionCovarianceTest, LiftsAPositiveButTooSmallEigenvalue) {
  Matrix6d p = Matrix6d::Identity();
  p(5, 5) = 1e-13;  // positive definite, but below the floor
  bool repaired = false;
  ASSERT_TRUE(ConditionCovariance(p, &repaired).ok());
  EXPECT_TRUE(repaired);
  EXPECT_NEAR(p(5, 5), kMinCovarianceEigenvalue, 1e-15);
  EXPECT_NEAR(p(0, 0), 1.0, 1e-15);
}

TEST(ConditionCovarianceTest, RepairsARoundingAsymmetricNearSingularMatrix) {
  // Rank-1 plus rounding-sized asymmetric noise: what a near-singular update
  // leaves behind.
  Eigen::Matrix3d m = Eigen::Vector3d(1.0, 2.0, 3.0) * Eigen::Vector3d(1.0, 2.0, 3.0).transpose();
  m(0, 2) += 1e-14;
  m(2, 1) -= 1e-14;
  bool repaired = false;
  ASSERT_TRUE(ConditionCovariance(m, &repaired).ok());
  EXPECT_TRUE(repaired);
  EXPECT_EQ(m, m.transpose());
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(m).info(), Eigen::Success);
}

TEST(ConditionCovarianceTest, RejectsNonFiniteEntriesAndLeavesTheMatrix) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    m(1, 2) = bad;
    const Eigen::Matrix3d before = m;
    bool repaired = true;
    const absl::Status status = ConditionCovariance(m, &repaired);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_FALSE(repaired);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (i == 1 && j == 2) continue;
        EXPECT_EQ(m(i, j), before(i, j));
      }
    }
  }
}

TEST(ConditionCovarianceTest, RejectsANonSquareMatrix) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(3, 4);
  EXPECT_EQ(ConditionCovariance(m).code(), absl::StatusCode::kInvalidArgument);
}

TEST(ConditionCovarianceTest, WorksOnABlockOfALargerMatrix) {
  Matrix6d p = Matrix6d::Identity();
  p(0, 0) = -2.0;
  bool repaired = false;
  ASSERT_TRUE(ConditionCovariance(p.topLeftCorner<3, 3>(), &repaired).ok());
  EXPECT_TRUE(repaired);
  EXPECT_NEAR(p(0, 0), kMinCovarianceEigenvalue, 1e-15);
  EXPECT_EQ(p(5, 5), 1.0);
}

}  // namespace
}  // namespace uavtrack::filter

namespace uavtrack::filter {
namespace {

TEST(ConditionCovarianceTest, ARepairAtLargeScaleIsPositiveDefiniteOrReported) {
  // Eigenvalues {1e8, 1e8, 1, 1, 1e-3, -1e-3} in random bases: next to 1e8,
  // an absolute floor of 1e-9 is below rounding, and an OK result must still
  // pass Cholesky.
  std::srand(7);
  int ok = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::HouseholderQR<Matrix6d> qr(Matrix6d::Random());
    const Matrix6d q = qr.householderQ();
    Vector6d values;
    values << 1e8, 1e8, 1.0, 1.0, 1e-3, -1e-3;
    Matrix6d m = q * values.asDiagonal() * q.transpose();
    bool repaired = false;
    if (!ConditionCovariance(m, &repaired).ok()) continue;  // reported: acceptable
    ++ok;
    EXPECT_TRUE(repaired);
    EXPECT_EQ(Eigen::LLT<Matrix6d>(m).info(), Eigen::Success) << "trial " << trial;
  }
  EXPECT_GT(ok, 250);
}

}  // namespace
}  // namespace uavtrack::filter

#include "lib/filter/constant_velocity.h"

#include <gtest/gtest.h>

namespace uavtrack::filter {
namespace {

TEST(ConstantVelocityTest, TransitionMatrixIsTheClosedForm) {
  const double dt = 0.1;
  const Matrix6d f = TransitionMatrix(dt);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      double expected = (i == j) ? 1.0 : 0.0;
      if (i < 3 && j == i + 3) expected = dt;
      EXPECT_EQ(f(i, j), expected) << i << "," << j;
    }
  }
  // Moves a position by dt times the velocity, leaves the velocity.
  Vector6d x;
  x << 1.0, 2.0, 3.0, -4.0, 5.0, 0.5;
  const Vector6d moved = f * x;
  EXPECT_NEAR(moved(0), 0.6, 1e-15);
  EXPECT_NEAR(moved(1), 2.5, 1e-15);
  EXPECT_NEAR(moved(2), 3.05, 1e-15);
  EXPECT_EQ(moved.tail<3>(), x.tail<3>());
}

TEST(ConstantVelocityTest, ProcessNoiseIsTheClosedForm) {
  // Q = q^2 [dt^4/4 I, dt^3/2 I; dt^3/2 I, dt^2 I].
  for (const double dt : {0.1, 0.05, 1.3}) {
    for (const double q : {0.3, 1.5, 5.0}) {
      const Matrix6d got = ProcessNoise(dt, q);
      const double q2 = q * q;
      Matrix6d expected = Matrix6d::Zero();
      expected.topLeftCorner<3, 3>() = q2 * dt * dt * dt * dt / 4.0 * Eigen::Matrix3d::Identity();
      expected.topRightCorner<3, 3>() = q2 * dt * dt * dt / 2.0 * Eigen::Matrix3d::Identity();
      expected.bottomLeftCorner<3, 3>() = q2 * dt * dt * dt / 2.0 * Eigen::Matrix3d::Identity();
      expected.bottomRightCorner<3, 3>() = q2 * dt * dt * Eigen::Matrix3d::Identity();
      EXPECT_LE((got - expected).cwiseAbs().maxCoeff(), 1e-15 * (1.0 + expected.norm()))
          << "dt " << dt << " q " << q << "\n" << got;
      EXPECT_EQ(got, got.transpose());
    }
  }
}

TEST(ConstantVelocityTest, ZeroIntervalIsIdentityWithoutNoise) {
  EXPECT_EQ(TransitionMatrix(0.0), Matrix6d::Identity());
  EXPECT_EQ(ProcessNoise(0.0, 5.0), Matrix6d::Zero());
}

TEST(ConstantVelocityTest, MeasurementMatrixSelectsThePosition) {
  const Eigen::Matrix<double, 3, 6> h = MeasurementMatrix();
  Vector6d x;
  x << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  EXPECT_EQ(h * x, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(h.leftCols<3>(), Eigen::Matrix3d::Identity());
  EXPECT_EQ(h.rightCols<3>(), Eigen::Matrix3d::Zero());
}

}  // namespace
}  // namespace uavtrack::filter

#include "lib/filter/constant_velocity.h"

namespace uavtrack::filter {
namespace {

// G = [dt^2/2 I; dt I] (6x3): how a constant acceleration held over one step
// moves position and velocity (eq. 4's noise gain).
Eigen::Matrix<double, 6, 3> NoiseGain(double dt_s) {
  Eigen::Matrix<double, 6, 3> g;
  g.topRows<3>() = 0.5 * dt_s * dt_s * Eigen::Matrix3d::Identity();
  g.bottomRows<3>() = dt_s * Eigen::Matrix3d::Identity();
  return g;
}

}  // namespace

Matrix6d TransitionMatrix(double dt_s) {
  Matrix6d f = Matrix6d::Identity();
  f.topRightCorner<3, 3>() = dt_s * Eigen::Matrix3d::Identity();
  return f;
}

Matrix6d ProcessNoise(double dt_s, double q) {
  // Q = G q^2 I G^T exactly as written in the paper (eq. 4): the
  // piecewise-constant white-acceleration model, rank 3.
  // G G^T first: its (i, j) and (j, i) entries are the same products summed
  // in the same order, so Q is exactly symmetric.
  const Eigen::Matrix<double, 6, 3> g = NoiseGain(dt_s);
  const Matrix6d ggt = g * g.transpose();
  return (q * q) * ggt;
}

Eigen::Matrix<double, 3, 6> MeasurementMatrix() {
  Eigen::Matrix<double, 3, 6> h = Eigen::Matrix<double, 3, 6>::Zero();
  h.leftCols<3>() = Eigen::Matrix3d::Identity();
  return h;
}

}  // namespace uavtrack::filter

#include "lib/detect/cell_gaussian.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace uavtrack::detect {
namespace {

// A cell is a surface when the spread of its returns across its thinnest
// axis is under a quarter of the spread along the next (squared here).
constexpr float kSurfaceRatio2 = 16.0f;

}  // namespace

void CellGaussian::Add(const Eigen::Vector3f& x, float max_weight) {
  if (weight_ >= max_weight) {
    const float keep = (max_weight - 1.0f) / max_weight;
    weight_ *= keep;
    scatter_ *= keep;
  }
  weight_ += 1.0f;
  ++pending_;
  const Eigen::Vector3f delta = x - mean_;
  mean_ += delta / weight_;
  const Eigen::Vector3f after = x - mean_;
  // Element by element, the same products and sums as the outer-product
  // expression, which GCC compiled through a store to the stack and a wider
  // load back (a stalled store forwarding at every return learned).
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) scatter_(r, c) += delta[r] * after[c];
  }
}

void CellGaussian::Update(const CellShapeOptions& options) {
  pending_ = 0;
  const float floor = options.floor_variance;
  // Welford's update keeps the scatter symmetric only up to rounding.
  covariance_ = (0.5f / weight_) * (scatter_ + scatter_.transpose());
  covariance_.diagonal().array() += floor;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eigen;
  eigen.computeDirect(covariance_);
  const Eigen::Vector3f variances = eigen.eigenvalues().cwiseMax(floor);
  const Eigen::Matrix3f& axes = eigen.eigenvectors();  // columns, by increasing variance
  thin_axis_ = axes.col(0);
  // The returns of foliage fill a volume, clumps behind clumps seen through
  // the gaps now and then; a wall's or a roof's lie on a plane.
  surface_ = (variances[0] - floor) * kSurfaceRatio2 < (variances[1] - floor);
  // A surface is seen a little at a time: a roof at grazing incidence along
  // a few curves of the pattern per scan, a wall at the edge of the field
  // of view or of an occlusion only when the observer sways. Along the axes
  // in which the returns already spread (sigma of two floors or more), the
  // structure is taken to continue with at least surface_variance, within
  // the cell and past it, so that the next part of it to come into view is
  // explained before it is learned. Never across the thin axis (a UAV 1 m
  // in front of a wall), never across a line (a pole, an edge).
  information_.setZero();
  for (int i = 0; i < 3; ++i) {
    const float v = i > 0 && variances[i] >= 4.0f * floor ? std::max(variances[i], options.surface_variance)
                                                          : variances[i];
    information_ += axes.col(i) * axes.col(i).transpose() / v;
  }
}

float CellGaussian::WidthAcross(const Eigen::Vector3f& u) const {
  const Eigen::Vector3f e1 = u.unitOrthogonal();
  const Eigen::Vector3f e2 = u.cross(e1);
  const float a = e1.dot(covariance_ * e1), b = e1.dot(covariance_ * e2), c = e2.dot(covariance_ * e2);
  const float narrowest = 0.5f * (a + c) - std::sqrt(0.25f * (a - c) * (a - c) + b * b);
  return 2.0f * std::sqrt(std::max(narrowest, 0.0f));
}

}  // namespace uavtrack::detect

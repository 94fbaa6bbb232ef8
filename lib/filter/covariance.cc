#include "lib/filter/covariance.h"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "absl/strings/str_cat.h"

namespace uavtrack::filter {
namespace {

// Lifts the eigenvalues of the symmetric `matrix` below the floor to it:
// the rare repair, on a dynamic-size matrix whatever the size (one
// eigensolver instantiation instead of one per size; the allocation is
// paid only when a covariance needs repairing).
absl::Status Repair(Eigen::Ref<Eigen::MatrixXd> matrix, bool* repaired) {
  // Keep the eigenvectors and every eigenvalue that is large enough, and
  // lift the others to the floor: the nearest (in Frobenius norm) matrix
  // whose spectrum respects the floor. The floor is relative as well as
  // absolute: next to an eigenvalue of 1e8, rounding in V diag V^T alone is
  // larger than 1e-9.
  const Eigen::MatrixXd symmetric = matrix;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(symmetric);
  const double floor = std::max(
      kMinCovarianceEigenvalue,
      16.0 * Eigen::NumTraits<double>::epsilon() * eigen.eigenvalues().cwiseAbs().maxCoeff());
  if (eigen.eigenvalues().minCoeff() >= floor) return absl::OkStatus();  // marginal LLT
  const Eigen::VectorXd clamped = eigen.eigenvalues().cwiseMax(floor);
  const Eigen::MatrixXd rebuilt = eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
  matrix = 0.5 * (rebuilt + rebuilt.transpose());
  if (repaired != nullptr) *repaired = true;
  if (Eigen::LLT<Eigen::MatrixXd>(Eigen::MatrixXd(matrix)).info() != Eigen::Success) {
    return absl::InvalidArgumentError("covariance could not be repaired to positive definite");
  }
  return absl::OkStatus();
}

// Conditions a square matrix of type M (fixed-size for the filter's 3x3 and
// 6x6, so that the hot path allocates nothing; dynamic otherwise).
template <typename M>
absl::Status Condition(Eigen::Ref<Eigen::MatrixXd> matrix, bool* repaired) {
  // For an already symmetric matrix this is bit-exact: (a + a) / 2 == a.
  const M symmetric = 0.5 * (matrix + matrix.transpose());
  matrix = symmetric;
  // Every eigenvalue exceeds the floor exactly when M - floor I is positive
  // definite, and a Cholesky factorisation decides that far more cheaply
  // than an eigen-decomposition, which the common (healthy) case never needs.
  const M shifted = symmetric - kMinCovarianceEigenvalue * M::Identity(symmetric.rows(), symmetric.cols());
  if (Eigen::LLT<M>(shifted).info() == Eigen::Success) return absl::OkStatus();
  return Repair(matrix, repaired);
}

}  // namespace

absl::Status ConditionCovariance(Eigen::Ref<Eigen::MatrixXd> matrix, bool* repaired) {
  if (repaired != nullptr) *repaired = false;
  if (matrix.rows() != matrix.cols() || matrix.rows() == 0) {
    return absl::InvalidArgumentError(absl::StrCat("covariance is ", matrix.rows(), "x",
                                                   matrix.cols(), ": must be square, non-empty"));
  }
  if (!matrix.allFinite()) {
    return absl::InvalidArgumentError("covariance has a non-finite entry: cannot be repaired");
  }
  switch (matrix.rows()) {
    case 3:
      return Condition<Eigen::Matrix3d>(matrix, repaired);
    case 6:
      return Condition<Eigen::Matrix<double, 6, 6>>(matrix, repaired);
    default:
      return Condition<Eigen::MatrixXd>(matrix, repaired);
  }
}

}  // namespace uavtrack::filter

// Keeping covariances usable: every filter step ends by symmetrising its
// covariance and checking that it is positive definite (paper Sec. III-C2).
// Rounding makes a long-running covariance drift asymmetric and, with
// near-singular updates, indefinite; an indefinite covariance would make the
// gate and the likelihoods meaningless, so it is repaired here or reported,
// never passed on.
#ifndef UAVTRACK_FILTER_COVARIANCE_H_
#define UAVTRACK_FILTER_COVARIANCE_H_

#include <Eigen/Core>

#include "absl/status/status.h"

namespace uavtrack::filter {

// Smallest eigenvalue a repaired covariance keeps, in the matrix's units
// (1e-9 m^2 is a 0.03 mm standard deviation: far below any real uncertainty,
// far above rounding).
inline constexpr double kMinCovarianceEigenvalue = 1e-9;

// Replaces `matrix` by (M + M^T) / 2; if that is not positive definite
// (Cholesky fails or an eigenvalue is below kMinCovarianceEigenvalue), clamps
// its eigenvalues up to the larger of kMinCovarianceEigenvalue and 16 eps
// times the largest one (at large scales rounding alone exceeds 1e-9).
// `repaired`, when given, is set to whether the clamp was needed.
// InvalidArgument when an entry is not finite (such a matrix cannot be
// repaired and is left as it was) or when even the repaired matrix fails
// Cholesky: the failure is reported, never passed on.
absl::Status ConditionCovariance(Eigen::Ref<Eigen::MatrixXd> matrix, bool* repaired = nullptr);

}  // namespace uavtrack::filter

#endif  // UAVTRACK_FILTER_COVARIANCE_H_

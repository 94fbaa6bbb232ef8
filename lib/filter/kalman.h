// Kalman prediction and update for one constant-velocity model, including
// the probabilistic-data-association update that JPDA needs (Bar-Shalom &
// Fortmann 1988, Sec. 6.4): the combined innovation and the
// spread-of-innovations term. The single-measurement update is the special
// case of one measurement with weight 1.
#ifndef UAVTRACK_FILTER_KALMAN_H_
#define UAVTRACK_FILTER_KALMAN_H_

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/filter/gaussian_state.h"

namespace uavtrack::filter {

// x_{k|k-1} = F x, P_{k|k-1} = F P F^T + Q (eq. 4), conditioned.
// InvalidArgument for dt < 0, q < 0, a non-finite dt or q, or a non-finite
// result (or one ConditionCovariance rejects).
absl::StatusOr<GaussianState> PredictConstantVelocity(const GaussianState& state, double dt_s,
                                                      double q);

// The predicted measurement z_hat = H x and S = H P H^T + R (eq. 10), with
// S's inverse and log-determinant for gating and likelihoods.
struct MeasurementPrediction {
  Eigen::Vector3d z_hat = Eigen::Vector3d::Zero();
  Eigen::Matrix3d innovation_covariance = Eigen::Matrix3d::Identity();  // S
  Eigen::Matrix3d inverse = Eigen::Matrix3d::Identity();                // S^-1
  double log_det = 0.0;                                                 // ln |S|
};
// InvalidArgument when S is not positive definite (cannot happen for a
// conditioned P and positive-definite R).
absl::StatusOr<MeasurementPrediction> PredictMeasurement(const GaussianState& predicted,
                                                         const Eigen::Matrix3d& R);

// d^2 = y^T S^-1 y, y = z - z_hat.
double MahalanobisSquared(const MeasurementPrediction& prediction, const Eigen::Vector3d& z);
// ln N(z; z_hat, S).
double LogLikelihood(const MeasurementPrediction& prediction, const Eigen::Vector3d& z);

struct WeightedMeasurement {
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  double weight = 0.0;  // beta_j: probability that z is this track's
};

// The PDA update of `predicted` (whose measurement prediction is
// `prediction`, from the same R) with measurements of weights beta_j and the
// no-measurement weight beta_0 = 1 - sum beta_j:
//   nu = sum_j beta_j y_j,  x = x_pred + K nu,
//   P = beta_0 P_pred + (1 - beta_0) P_c + K (sum_j beta_j y_j y_j^T - nu nu^T) K^T,
// with K = P_pred H^T S^-1 and P_c the Joseph-form updated covariance
// (I - K H) P_pred (I - K H)^T + K R K^T. With one measurement of weight 1
// this is the standard Kalman update in Joseph form; with no measurements it
// returns `predicted`. The result is conditioned (ConditionCovariance).
// InvalidArgument when a weight is negative or non-finite, the weights sum
// to more than 1 + 1e-9, a measurement of non-zero weight is not finite, or a
// result is not finite. Measurements of weight 0 are ignored.
absl::StatusOr<GaussianState> PdaUpdate(const GaussianState& predicted,
                                        const MeasurementPrediction& prediction,
                                        const Eigen::Matrix3d& R,
                                        absl::Span<const WeightedMeasurement> measurements);

}  // namespace uavtrack::filter

#endif  // UAVTRACK_FILTER_KALMAN_H_

#include "lib/filter/kalman.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "lib/core/status_macros.h"
#include "lib/filter/constant_velocity.h"
#include "lib/filter/covariance.h"

namespace uavtrack::filter {
namespace {

using Matrix36d = Eigen::Matrix<double, 3, 6>;
using Matrix63d = Eigen::Matrix<double, 6, 3>;

// ln(2 pi), for the normalising constant of a 3-D Gaussian.
constexpr double kLogTwoPi = 1.8378770664093454835606594728112;

// Sums of weights are allowed to exceed 1 by this much (rounding in the
// associator's normalisation), not more.
constexpr double kWeightSumTolerance = 1e-9;

absl::Status CheckFinite(const GaussianState& state, absl::string_view what) {
  if (!state.mean.allFinite() || !state.covariance.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat(what, " is not finite"));
  }
  return absl::OkStatus();
}

// The checks of PdaUpdate's contract on the weights; returns their sum.
absl::StatusOr<double> CheckWeights(absl::Span<const WeightedMeasurement> measurements) {
  double sum = 0.0;
  for (size_t j = 0; j < measurements.size(); ++j) {
    const double w = measurements[j].weight;
    if (!std::isfinite(w) || w < 0.0) {
      return absl::InvalidArgumentError(
          absl::StrCat("measurement ", j, " has weight ", w, ": must be finite and >= 0"));
    }
    if (w > 0.0 && !measurements[j].z.allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("measurement ", j, " is not finite"));
    }
    sum += w;
  }
  if (sum > 1.0 + kWeightSumTolerance) {
    return absl::InvalidArgumentError(
        absl::StrCat("measurement weights sum to ", sum, ": must be <= 1"));
  }
  return sum;
}

}  // namespace

absl::StatusOr<GaussianState> PredictConstantVelocity(const GaussianState& state, double dt_s,
                                                      double q) {
  if (!std::isfinite(dt_s) || dt_s < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("prediction interval dt = ", dt_s, " s: must be finite and >= 0"));
  }
  if (!std::isfinite(q) || q < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("acceleration noise q = ", q, ": must be finite and >= 0"));
  }
  // Eq. 4: x = F x, P = F P F^T + Q.
  const Matrix6d f = TransitionMatrix(dt_s);
  GaussianState predicted;
  predicted.mean = f * state.mean;
  predicted.covariance = f * state.covariance * f.transpose() + ProcessNoise(dt_s, q);
  UAVTRACK_RETURN_IF_ERROR(CheckFinite(predicted, "predicted state"));
  UAVTRACK_RETURN_IF_ERROR(ConditionCovariance(predicted.covariance));
  return predicted;
}

absl::StatusOr<MeasurementPrediction> PredictMeasurement(const GaussianState& predicted,
                                                         const Eigen::Matrix3d& R) {
  UAVTRACK_RETURN_IF_ERROR(CheckFinite(predicted, "predicted state"));
  if (!R.allFinite()) return absl::InvalidArgumentError("measurement noise R is not finite");
  // Eq. 10: z_hat = H x, S = H P H^T + R; with H = [I 0] this is the
  // position block of P, taken directly rather than by two products.
  MeasurementPrediction out;
  out.z_hat = predicted.mean.head<3>();
  const Eigen::Matrix3d s = predicted.covariance.topLeftCorner<3, 3>() + R;
  out.innovation_covariance = 0.5 * (s + s.transpose());
  const Eigen::LLT<Eigen::Matrix3d> llt(out.innovation_covariance);
  if (llt.info() != Eigen::Success) {
    return absl::InvalidArgumentError("innovation covariance S is not positive definite");
  }
  out.inverse = llt.solve(Eigen::Matrix3d::Identity());
  out.inverse = 0.5 * (out.inverse + out.inverse.transpose());
  // ln |S| = 2 sum ln L_ii for S = L L^T.
  out.log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  if (!out.inverse.allFinite() || !std::isfinite(out.log_det)) {
    return absl::InvalidArgumentError("innovation covariance S is numerically singular");
  }
  return out;
}

double MahalanobisSquared(const MeasurementPrediction& prediction, const Eigen::Vector3d& z) {
  const Eigen::Vector3d y = z - prediction.z_hat;
  return y.dot(prediction.inverse * y);
}

double LogLikelihood(const MeasurementPrediction& prediction, const Eigen::Vector3d& z) {
  // ln N(z; z_hat, S) = -(d^2 + ln|S| + 3 ln 2 pi) / 2.
  return -0.5 * (MahalanobisSquared(prediction, z) + prediction.log_det + 3.0 * kLogTwoPi);
}

absl::StatusOr<GaussianState> PdaUpdate(const GaussianState& predicted,
                                        const MeasurementPrediction& prediction,
                                        const Eigen::Matrix3d& R,
                                        absl::Span<const WeightedMeasurement> measurements) {
  UAVTRACK_ASSIGN_OR_RETURN(const double weight_sum, CheckWeights(measurements));
  if (weight_sum == 0.0) return predicted;  // nothing is this track's: no update
  // Rounding may push the sum a hair above 1; beta_0 is a probability.
  const double beta_0 = std::max(0.0, 1.0 - weight_sum);

  // K = P H^T S^-1, with P H^T the first three columns of P.
  const Matrix63d k = predicted.covariance.leftCols<3>() * prediction.inverse;

  // Combined innovation nu = sum beta_j y_j and the spread sum beta_j y y^T.
  Eigen::Vector3d nu = Eigen::Vector3d::Zero();
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const WeightedMeasurement& m : measurements) {
    if (m.weight == 0.0) continue;
    const Eigen::Vector3d y = m.z - prediction.z_hat;
    nu += m.weight * y;
    spread += m.weight * y * y.transpose();
  }
  spread -= nu * nu.transpose();

  // Joseph form: (I - K H) P (I - K H)^T + K R K^T stays symmetric PSD
  // under rounding, unlike (I - K H) P.
  const Matrix6d a = Matrix6d::Identity() - k * MeasurementMatrix();
  const Matrix6d p_c = a * predicted.covariance * a.transpose() + k * R * k.transpose();

  GaussianState updated;
  updated.mean = predicted.mean + k * nu;
  updated.covariance = beta_0 * predicted.covariance + (1.0 - beta_0) * p_c +
                       k * spread * k.transpose();
  UAVTRACK_RETURN_IF_ERROR(CheckFinite(updated, "updated state"));
  UAVTRACK_RETURN_IF_ERROR(ConditionCovariance(updated.covariance));
  return updated;
}

}  // namespace uavtrack::filter

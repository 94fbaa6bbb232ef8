// The interacting multiple model filter of every track (Blom & Bar-Shalom
// 1988; paper Sec. III-C2, eqs. 6-9): three constant-velocity sub-models that
// differ only in acceleration noise q (hover, cruise, evasive), switching
// under a Markov chain Pi.
//
// The update takes weighted measurements so that one filter serves both
// associators: a Hungarian assignment passes one measurement of weight 1
// (the paper's eqs. 8-9 exactly); JPDA passes every gated measurement with its
// marginal beta_j. With weights, the update is the exact IMM-PDA posterior
// for the Gaussian-mixture prediction: with N_j^m = N(z_j; z_hat^m, S^m) and
// the mixture N_j = sum_m mu_pred^m N_j^m that the association used,
//   mu^m    ~ mu_pred^m (beta_0 + sum_j beta_j N_j^m / N_j),
//   beta_j^m = beta_j (N_j^m / N_j) / (beta_0 + sum_l beta_l N_l^m / N_l),
// and sub-model m takes the PDA update with the weights beta_j^m (kalman.h).
// For one measurement of weight 1 this reduces to eq. 8. The ratios
// N_j^m / N_j are formed in the log domain (log-sum-exp), so a measurement
// far from every model, whose densities all underflow to 0, still gives
// finite weights rather than 0/0.
#ifndef UAVTRACK_FILTER_IMM_FILTER_H_
#define UAVTRACK_FILTER_IMM_FILTER_H_

#include <array>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/filter/gaussian_state.h"
#include "lib/filter/kalman.h"

namespace uavtrack::filter {

inline constexpr int kImmModels = 3;

struct ImmParameters {
  // Acceleration noise of each sub-model (m/s^2): q_low, q_med, q_high.
  std::array<double, kImmModels> q = {0.3, 1.5, 5.0};
  // Pi: transition(i, j) = P(model j now | model i at the previous step).
  // Default: 0.95 on the diagonal, the rest split equally (the tracker's
  // default). Not the identity: with no switching, one outlier can drive a
  // model's probability to exactly 0 and it never recovers.
  Eigen::Matrix3d transition = (Eigen::Matrix3d() << 0.95, 0.025, 0.025,  //
                                0.025, 0.95, 0.025,                       //
                                0.025, 0.025, 0.95).finished();
  // Measurement noise covariance R (m^2).
  Eigen::Matrix3d measurement_noise = Eigen::Matrix3d::Identity() * 0.0225;
};

// OK when every q is finite and > 0, Pi's entries are in [0, 1] with rows
// summing to 1 within 1e-9, and R is symmetric positive definite; otherwise
// InvalidArgument naming the offending part.
absl::Status ValidateImmParameters(const ImmParameters& parameters);

struct ImmState {
  std::array<GaussianState, kImmModels> models;
  Eigen::Vector3d probabilities = Eigen::Vector3d::Constant(1.0 / kImmModels);  // mu
};

// Every sub-model starts at `initial`, with model probabilities `mu`.
ImmState StartImm(const GaussianState& initial, const Eigen::Vector3d& mu);

// The moment-matched fusion of eq. 9 (also used for the fused prediction).
GaussianState FuseImm(const std::array<GaussianState, kImmModels>& models,
                      const Eigen::Vector3d& mu);
// The fused estimate of a filter state: FuseImm(state.models, state.probabilities).
inline GaussianState FuseImm(const ImmState& state) {
  return FuseImm(state.models, state.probabilities);
}

struct ImmPrediction {
  std::array<GaussianState, kImmModels> models;             // x^(m)_{k|k-1}
  std::array<MeasurementPrediction, kImmModels> measurements;  // z_hat^(m), S^(m)
  Eigen::Vector3d probabilities = Eigen::Vector3d::Zero();  // mu_{k|k-1}
  GaussianState fused;                                      // eq. 9 on the above
  MeasurementPrediction fused_measurement;                  // from `fused`
};

// Mixing (eqs. 6-7), then each sub-model's prediction over dt_s (>= 0).
// A model that no model can switch into (mu_pred^j = 0, e.g. a zero column of
// Pi) has no mixing weights; it keeps its own state unmixed, with
// probability 0. InvalidArgument for dt < 0, invalid `parameters`
// (ValidateImmParameters), probabilities that are negative, non-finite or all
// 0, or a covariance that cannot be conditioned.
absl::StatusOr<ImmPrediction> ImmPredict(const ImmState& state, double dt_s,
                                         const ImmParameters& parameters);

// ln sum_m mu_pred^m N(z; z_hat^m, S^m): the track's likelihood of z, which
// the JPDA associator turns into association weights.
double ImmLogLikelihood(const ImmPrediction& prediction, const Eigen::Vector3d& z);

// The update described above; no measurements (or all weights 0) leaves the
// prediction (mu = mu_pred). InvalidArgument as PdaUpdate, for invalid
// `parameters`, or when the model probabilities cannot be normalised.
absl::StatusOr<ImmState> ImmUpdate(const ImmPrediction& prediction,
                                   absl::Span<const WeightedMeasurement> measurements,
                                   const ImmParameters& parameters);

}  // namespace uavtrack::filter

#endif  // UAVTRACK_FILTER_IMM_FILTER_H_

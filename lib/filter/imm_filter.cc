#include "lib/filter/imm_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "lib/core/status_macros.h"
#include "lib/filter/covariance.h"

namespace uavtrack::filter {
namespace {

// Row sums of Pi and sums of association weights may differ from 1 by
// rounding (a hand-written configuration, an associator's normalisation),
// not by more.
constexpr double kProbabilityTolerance = 1e-9;

constexpr double kNegativeInfinity = -std::numeric_limits<double>::infinity();

// ln sum_i exp(terms_i) without overflow or underflow: the largest term is
// factored out, so a sum of likelihoods that are each far below the smallest
// double still has a finite logarithm. -inf when every term is -inf.
template <typename Terms>
double LogSumExp(const Terms& terms) {
  double largest = kNegativeInfinity;
  for (const double t : terms) largest = std::max(largest, t);
  if (largest == kNegativeInfinity) return kNegativeInfinity;
  double sum = 0.0;
  for (const double t : terms) sum += std::exp(t - largest);
  return largest + std::log(sum);
}

// ln p, with ln 0 = -inf (a model or event that cannot happen).
double SafeLog(double p) { return p > 0.0 ? std::log(p) : kNegativeInfinity; }

// Model probabilities as a caller passed them: finite, >= 0, not all 0.
// Returned normalised, which also removes the slow drift of repeated
// rounding.
absl::StatusOr<Eigen::Vector3d> NormalisedProbabilities(const Eigen::Vector3d& mu,
                                                        absl::string_view what) {
  if (!mu.allFinite() || (mu.array() < 0.0).any()) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " (", mu(0), ", ", mu(1), ", ", mu(2), "): must be finite and >= 0"));
  }
  const double sum = mu.sum();
  if (!(sum > 0.0)) {
    return absl::InvalidArgumentError(absl::StrCat(what, " sum to 0: cannot be normalised"));
  }
  return Eigen::Vector3d(mu / sum);
}

// Eqs. 6-7: the initial condition of model j, a moment-matched mix of every
// model's posterior with the weights mu^(i|j) = pi_ij mu^i / mu_pred^j.
// When no model can switch into j (sum_i pi_ij mu^i = 0, e.g. a zero column
// of Pi) the weights are 0/0; j then keeps its own state unmixed. Its
// probability is 0, so this choice affects no fused output, and it leaves j
// a usable state rather than NaN.
GaussianState MixedInitialCondition(const ImmState& state, const Eigen::Vector3d& mu,
                                    const Eigen::Matrix3d& transition, int j) {
  Eigen::Vector3d weights;
  for (int i = 0; i < kImmModels; ++i) weights(i) = transition(i, j) * mu(i);
  const double normaliser = weights.sum();  // mu_pred^j, as summed here
  if (!(normaliser > 0.0)) return state.models[j];
  weights /= normaliser;

  GaussianState mixed;
  mixed.mean.setZero();
  for (int i = 0; i < kImmModels; ++i) mixed.mean += weights(i) * state.models[i].mean;
  mixed.covariance.setZero();
  for (int i = 0; i < kImmModels; ++i) {
    const Vector6d delta = state.models[i].mean - mixed.mean;  // delta^(ij)
    mixed.covariance += weights(i) * (state.models[i].covariance + delta * delta.transpose());
  }
  return mixed;
}

// Per-measurement weights of the IMM-PDA update (header comment), kept in the
// log domain: the likelihood ratio N_j^m / N_j of a measurement many sigma
// from every model is a ratio of two numbers that both underflow to 0.
struct ModelWeights {
  Eigen::Vector3d log_posterior_unnormalised;  // ln mu_pred^m + ln(beta_0 + sum ...)
  std::array<std::vector<double>, kImmModels> beta;  // beta_j^m
};

absl::StatusOr<ModelWeights> ComputeModelWeights(
    const ImmPrediction& prediction, const Eigen::Vector3d& mu_pred,
    absl::Span<const WeightedMeasurement> active, double beta_0) {
  const size_t n = active.size();
  Eigen::Vector3d log_mu_pred;
  for (int m = 0; m < kImmModels; ++m) log_mu_pred(m) = SafeLog(mu_pred(m));

  // log_ratio[j](m) = ln N_j^m - ln N_j.
  std::vector<Eigen::Vector3d> log_ratio(n);
  for (size_t j = 0; j < n; ++j) {
    Eigen::Vector3d log_n;  // ln N_j^m
    for (int m = 0; m < kImmModels; ++m) {
      log_n(m) = LogLikelihood(prediction.measurements[m], active[j].z);
    }
    const Eigen::Vector3d joint = log_mu_pred + log_n;  // ln mu_pred^m N_j^m
    const double log_mixture = LogSumExp(joint);       // ln N_j
    if (!std::isfinite(log_mixture) || !log_n.allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrCat("measurement ", j, " has no finite likelihood under the prediction"));
    }
    log_ratio[j] = log_n.array() - log_mixture;
  }

  ModelWeights out;
  const double log_beta_0 = SafeLog(beta_0);
  std::vector<double> terms(n + 1);
  for (int m = 0; m < kImmModels; ++m) {
    // terms: ln beta_0 and ln beta_j + ln(N_j^m / N_j).
    terms[0] = log_beta_0;
    for (size_t j = 0; j < n; ++j) terms[j + 1] = std::log(active[j].weight) + log_ratio[j](m);
    const double log_denominator = LogSumExp(terms);  // ln(beta_0 + sum_l ...)
    out.log_posterior_unnormalised(m) = log_mu_pred(m) + log_denominator;
    out.beta[m].resize(n);
    for (size_t j = 0; j < n; ++j) out.beta[m][j] = std::exp(terms[j + 1] - log_denominator);
  }
  return out;
}

}  // namespace

absl::Status ValidateImmParameters(const ImmParameters& parameters) {
  for (int m = 0; m < kImmModels; ++m) {
    const double q = parameters.q[m];
    if (!std::isfinite(q) || q <= 0.0) {
      return absl::InvalidArgumentError(
          absl::StrCat("IMM q[", m, "] = ", q, ": must be finite and > 0"));
    }
  }
  const Eigen::Matrix3d& pi = parameters.transition;
  for (int i = 0; i < kImmModels; ++i) {
    for (int j = 0; j < kImmModels; ++j) {
      const double p = pi(i, j);
      if (!std::isfinite(p) || p < 0.0 || p > 1.0) {
        return absl::InvalidArgumentError(
            absl::StrCat("IMM transition(", i, ", ", j, ") = ", p, ": must be in [0, 1]"));
      }
    }
    const double row_sum = pi.row(i).sum();
    if (std::abs(row_sum - 1.0) > kProbabilityTolerance) {
      return absl::InvalidArgumentError(
          absl::StrCat("IMM transition row ", i, " sums to ", row_sum, ": must sum to 1"));
    }
  }
  const Eigen::Matrix3d& r = parameters.measurement_noise;
  if (!r.allFinite()) {
    return absl::InvalidArgumentError("IMM measurement noise R is not finite");
  }
  const double scale = std::max(1.0, r.cwiseAbs().maxCoeff());
  if ((r - r.transpose()).cwiseAbs().maxCoeff() > kProbabilityTolerance * scale) {
    return absl::InvalidArgumentError("IMM measurement noise R is not symmetric");
  }
  if (Eigen::LLT<Eigen::Matrix3d>(r).info() != Eigen::Success) {
    return absl::InvalidArgumentError("IMM measurement noise R is not positive definite");
  }
  return absl::OkStatus();
}

ImmState StartImm(const GaussianState& initial, const Eigen::Vector3d& mu) {
  ImmState state;
  state.models.fill(initial);
  state.probabilities = mu;
  return state;
}

GaussianState FuseImm(const std::array<GaussianState, kImmModels>& models,
                      const Eigen::Vector3d& mu) {
  // Eq. 9: the mixture's mean and covariance, the latter including the
  // spread of the model means (epsilon^(j)).
  GaussianState fused;
  fused.mean.setZero();
  for (int m = 0; m < kImmModels; ++m) fused.mean += mu(m) * models[m].mean;
  fused.covariance.setZero();
  for (int m = 0; m < kImmModels; ++m) {
    const Vector6d epsilon = models[m].mean - fused.mean;
    fused.covariance += mu(m) * (models[m].covariance + epsilon * epsilon.transpose());
  }
  fused.covariance = (0.5 * (fused.covariance + fused.covariance.transpose())).eval();
  return fused;
}

absl::StatusOr<ImmPrediction> ImmPredict(const ImmState& state, double dt_s,
                                         const ImmParameters& parameters) {
  UAVTRACK_RETURN_IF_ERROR(ValidateImmParameters(parameters));
  if (!std::isfinite(dt_s) || dt_s < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("IMM prediction interval dt = ", dt_s, " s: must be finite and >= 0"));
  }
  UAVTRACK_ASSIGN_OR_RETURN(const Eigen::Vector3d mu,
                            NormalisedProbabilities(state.probabilities, "model probabilities"));

  ImmPrediction out;
  // mu_pred^j = sum_i pi_ij mu^i; Pi's rows sum to 1, so this sums to 1 up
  // to rounding, which the normalisation removes.
  UAVTRACK_ASSIGN_OR_RETURN(
      out.probabilities,
      NormalisedProbabilities(parameters.transition.transpose() * mu,
                              "predicted model probabilities"));

  for (int j = 0; j < kImmModels; ++j) {
    GaussianState mixed = MixedInitialCondition(state, mu, parameters.transition, j);
    UAVTRACK_RETURN_IF_ERROR(ConditionCovariance(mixed.covariance));
    UAVTRACK_ASSIGN_OR_RETURN(out.models[j],
                              PredictConstantVelocity(mixed, dt_s, parameters.q[j]));
    UAVTRACK_ASSIGN_OR_RETURN(out.measurements[j],
                              PredictMeasurement(out.models[j], parameters.measurement_noise));
  }

  // Eq. 9 applied to the predicted models: the track's single predicted
  // state, for reporting and for gating.
  out.fused = FuseImm(out.models, out.probabilities);
  UAVTRACK_RETURN_IF_ERROR(ConditionCovariance(out.fused.covariance));
  UAVTRACK_ASSIGN_OR_RETURN(out.fused_measurement,
                            PredictMeasurement(out.fused, parameters.measurement_noise));
  return out;
}

double ImmLogLikelihood(const ImmPrediction& prediction, const Eigen::Vector3d& z) {
  Eigen::Vector3d terms;
  for (int m = 0; m < kImmModels; ++m) {
    terms(m) = SafeLog(prediction.probabilities(m)) + LogLikelihood(prediction.measurements[m], z);
  }
  return LogSumExp(terms);
}

absl::StatusOr<ImmState> ImmUpdate(const ImmPrediction& prediction,
                                   absl::Span<const WeightedMeasurement> measurements,
                                   const ImmParameters& parameters) {
  UAVTRACK_RETURN_IF_ERROR(ValidateImmParameters(parameters));
  UAVTRACK_ASSIGN_OR_RETURN(
      const Eigen::Vector3d mu_pred,
      NormalisedProbabilities(prediction.probabilities, "predicted model probabilities"));

  // Weight checks as PdaUpdate's; measurements of weight 0 carry no
  // information and are dropped here.
  std::vector<WeightedMeasurement> active;
  double weight_sum = 0.0;
  for (size_t j = 0; j < measurements.size(); ++j) {
    const WeightedMeasurement& m = measurements[j];
    if (!std::isfinite(m.weight) || m.weight < 0.0) {
      return absl::InvalidArgumentError(
          absl::StrCat("measurement ", j, " has weight ", m.weight, ": must be finite and >= 0"));
    }
    if (m.weight == 0.0) continue;
    if (!m.z.allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("measurement ", j, " is not finite"));
    }
    active.push_back(m);
    weight_sum += m.weight;
  }
  if (weight_sum > 1.0 + kProbabilityTolerance) {
    return absl::InvalidArgumentError(
        absl::StrCat("measurement weights sum to ", weight_sum, ": must be <= 1"));
  }

  ImmState out;
  if (active.empty()) {
    out.models = prediction.models;
    out.probabilities = mu_pred;
    return out;
  }
  const double beta_0 = std::max(0.0, 1.0 - weight_sum);

  UAVTRACK_ASSIGN_OR_RETURN(const ModelWeights weights,
                            ComputeModelWeights(prediction, mu_pred, active, beta_0));
  // mu^m ~ mu_pred^m (beta_0 + sum_j beta_j N_j^m / N_j); for one measurement
  // of weight 1 this is eq. 8, mu^m ~ mu_pred^m N^m.
  const double log_normaliser = LogSumExp(weights.log_posterior_unnormalised);
  if (!std::isfinite(log_normaliser)) {
    return absl::InvalidArgumentError("IMM model probabilities cannot be normalised");
  }
  for (int m = 0; m < kImmModels; ++m) {
    out.probabilities(m) = std::exp(weights.log_posterior_unnormalised(m) - log_normaliser);
  }

  std::vector<WeightedMeasurement> model_measurements = active;
  for (int m = 0; m < kImmModels; ++m) {
    for (size_t j = 0; j < active.size(); ++j) model_measurements[j].weight = weights.beta[m][j];
    UAVTRACK_ASSIGN_OR_RETURN(out.models[m],
                              PdaUpdate(prediction.models[m], prediction.measurements[m],
                                        parameters.measurement_noise, model_measurements));
  }
  return out;
}

}  // namespace uavtrack::filter

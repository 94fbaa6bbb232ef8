#include "lib/config/tracker_config.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "lib/config/field_checks.h"
#include "lib/config/proto_file.h"
#include "lib/core/status_macros.h"
#include "lib/core/status_prefix.h"

namespace uavtrack::config {
namespace {

// Row sums of a stochastic matrix may differ from 1 by rounding in a file
// written by hand with a few decimals, but not by more.
constexpr double kStochasticTolerance = 1e-9;

absl::Status CheckProbabilityVector(absl::string_view field, const double* values, int n) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    UAVTRACK_RETURN_IF_ERROR(
        CheckInRange(absl::StrCat(field, "[", i, "]"), values[i], 0.0, 1.0));
    sum += values[i];
  }
  if (std::abs(sum - 1.0) > kStochasticTolerance) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, " sums to ", sum, ": must sum to 1"));
  }
  return absl::OkStatus();
}

absl::Status ValidateMotion(const v1::MotionConfig& m) {
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("motion.q_low", m.q_low(), 1e-6, 1e3));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("motion.q_med", m.q_med(), 1e-6, 1e3));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("motion.q_high", m.q_high(), 1e-6, 1e3));
  UAVTRACK_RETURN_IF_ERROR(
      // 1 is the identity Pi: a model whose probability underflows to 0
      // after one outlier would never come back.
      CheckInRange("motion.model_stay_probability", m.model_stay_probability(), 0.0, 0.9999));
  if (m.transition_size() != 0) {
    if (m.transition_size() != 9) {
      return absl::InvalidArgumentError(absl::StrCat(
          "motion.transition has ", m.transition_size(), " values: must have 9 (3x3, row-major)"));
    }
    for (int row = 0; row < 3; ++row) {
      UAVTRACK_RETURN_IF_ERROR(CheckProbabilityVector(
          absl::StrCat("motion.transition row ", row), m.transition().data() + 3 * row, 3));
    }
  }
  if (m.initial_model_probabilities_size() != 0) {
    if (m.initial_model_probabilities_size() != 3) {
      return absl::InvalidArgumentError(
          absl::StrCat("motion.initial_model_probabilities has ",
                       m.initial_model_probabilities_size(), " values: must have 3"));
    }
    UAVTRACK_RETURN_IF_ERROR(CheckProbabilityVector("motion.initial_model_probabilities",
                                                    m.initial_model_probabilities().data(), 3));
  }
  // Below 1 mm the measurement noise is below the sensor's 2 cm range noise
  // and R becomes numerically singular next to a metre-scale covariance.
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("motion.measurement_sigma", m.measurement_sigma(), 1e-3, 100.0));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("motion.initial_velocity_sigma", m.initial_velocity_sigma(), 1e-3, 1e3));
  return absl::OkStatus();
}

absl::Status ValidateGating(const v1::GatingConfig& g) {
  // A gate of probability 1 is infinitely wide; below 1e-6 it admits nothing.
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("gating.gate_probability", g.gate_probability(), 1e-6, 1.0 - 1e-9));
  // The dormant gate is the wider one.
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("gating.dormant_gate_probability",
                                        g.dormant_gate_probability(), g.gate_probability(),
                                        1.0 - 1e-9));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("gating.min_innovation_sigma", g.min_innovation_sigma(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("gating.dormant_spread_speed", g.dormant_spread_speed(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("gating.max_dormant_distance", g.max_dormant_distance(), 0.0, 1e4));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("gating.dormant_extrapolation_horizon",
                                        g.dormant_extrapolation_horizon(), 0.0, 1e4));
  return absl::OkStatus();
}

absl::Status ValidateJipda(const v1::JipdaConfig& j) {
  // Survival 1 would let no track lose existence without a miss; below 0.01
  // per second no track would survive a tenth of a second unseen.
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.survival_per_second", j.survival_per_second(), 0.01, 0.999999));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.delete_existence", j.delete_existence(), 1e-9, 0.5));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("jipda.initial_existence", j.initial_existence(), j.delete_existence(), 0.99));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("jipda.confirm_existence", j.confirm_existence(), j.initial_existence(), 0.999999));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("jipda.dormant_existence", j.dormant_existence(), 1e-9, j.confirm_existence()));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.min_detection_probability", j.min_detection_probability(), 1e-6,
                                        0.999));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.max_detection_probability", j.max_detection_probability(),
                                        j.min_detection_probability(), 0.999));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.prior_detection_probability", j.prior_detection_probability(),
                                        1e-6, 0.999));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.reference_range", j.reference_range(), 0.1, 1e4));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.range_bin", j.range_bin(), 0.1, 1e4));
  // At most 10,000 bins.
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.max_range", j.max_range(), j.range_bin(), 1e4 * j.range_bin()));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.prior_weight", j.prior_weight(), 1e-3, 1e9));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("jipda.detection_memory_steps", j.detection_memory_steps(), 1.0, 1e12));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.clutter_cell", j.clutter_cell(), 0.1, 1e3));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.clutter_memory_steps", j.clutter_memory_steps(), 1.0, 1e9));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.min_clutter_density", j.min_clutter_density(), 1e-12, 1e6));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("jipda.max_clutter_cells", j.max_clutter_cells(), 1, 10000000));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("jipda.max_exact_side", j.max_exact_side(), 1, 20));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("jipda.max_star_events", j.max_star_events(), 1, 10000000));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.hide_rate", j.hide_rate(), 0.0, 1e3));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.reappear_rate", j.reappear_rate(), 0.0, 1e3));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jipda.resurrection_existence", j.resurrection_existence(),
                                        j.delete_existence(), 0.99));
  return absl::OkStatus();
}

absl::Status ValidateAssociation(const TrackerConfig& c) {
  if (!v1::AssociationMethod_IsValid(c.association())) {
    return absl::InvalidArgumentError(
        absl::StrCat("association = ", static_cast<int>(c.association()), ": unknown method"));
  }
  const auto& h = c.hungarian();
  // The Mahalanobis term is what makes the cost prefer likely pairs; without
  // it every assignment of gated pairs could cost the same.
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("hungarian.mahalanobis_weight", h.mahalanobis_weight(), 1e-6, 1e6));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("hungarian.anchor_weight", h.anchor_weight(), 0.0, 1e6));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("hungarian.velocity_weight", h.velocity_weight(), 0.0, 1e6));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("hungarian.miss_cost", h.miss_cost(), 1e-6, 1e6));
  const auto& j = c.jpda();
  // P_D = 1 would make a miss impossible (beta_0 = 0 for every gated track),
  // which no sparse-LiDAR detector achieves.
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("jpda.detection_probability", j.detection_probability(), 1e-6, 1.0 - 1e-6));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jpda.clutter_density", j.clutter_density(), 1e-12, 1e6));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("jpda.max_exact_side", j.max_exact_side(), 1, 20));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jpda.unresolved_distance", j.unresolved_distance(), 0.0, 100.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("jpda.unresolved_anchor_age", j.unresolved_anchor_age(), 0.0, 1e5));
  return ValidateJipda(c.jipda());
}

absl::Status ValidateManagement(const v1::ManagementConfig& m) {
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("management.confirm_window", m.confirm_window(), 1, 1000));
  UAVTRACK_RETURN_IF_ERROR(
      CheckIntInRange("management.confirm_hits", m.confirm_hits(), 1, m.confirm_window()));
  // Below 0.01 almost any detection in the gate would count as a hit.
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("management.hit_probability", m.hit_probability(), 0.01, 1.0));
  // 0 would make a confirmed track dormant at every step, hit or not.
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("management.dormant_after", m.dormant_after(), 1e-3, 1e5));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("management.delete_after", m.delete_after(), m.dormant_after(), 1e6));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("management.min_initiation_separation",
                                        m.min_initiation_separation(), 0.0, 1e4));
  UAVTRACK_RETURN_IF_ERROR(
      CheckIntInRange("management.min_initiation_points", m.min_initiation_points(), 1, 1 << 30));
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("management.confident_probability", m.confident_probability(), 0.0, 1.0));
  UAVTRACK_RETURN_IF_ERROR(CheckInRange("management.confident_gate_probability",
                                        m.confident_gate_probability(), 1e-6, 1.0 - 1e-9));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("management.max_tracks", m.max_tracks(), 1, 1000000));
  UAVTRACK_RETURN_IF_ERROR(CheckIntInRange("management.resurrection_confirm_hits", m.resurrection_confirm_hits(), 0,
                                           m.confirm_window()));
  return absl::OkStatus();
}

// Between a dormant track's resurrection radius and the initiation
// separation there must be no ring where a detection can neither resurrect
// the track nor start a new one.
absl::Status ValidateDormantReach(const TrackerConfig& c) {
  if (c.gating().max_dormant_distance() < c.management().min_initiation_separation()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "gating.max_dormant_distance = ", c.gating().max_dormant_distance(),
        ": must be >= management.min_initiation_separation = ",
        c.management().min_initiation_separation()));
  }
  return absl::OkStatus();
}

// The coast bound is off (0) or at least twice a track's spread right after
// a hit, sqrt(3) measurement_sigma: a smaller one would make every
// confirmed track dormant at its first miss.
absl::Status ValidateCoastSigma(const TrackerConfig& c) {
  const double sigma = c.management().max_coast_sigma();
  const double least = 2.0 * std::sqrt(3.0) * c.motion().measurement_sigma();
  if (sigma == 0.0 || (sigma >= least && sigma <= 1e4)) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat("management.max_coast_sigma = ", sigma,
                                                 ": must be 0 (off) or in [2 sqrt(3) motion.measurement_sigma = ",
                                                 least, ", 1e4] m"));
}

// P(chi^2_3 <= x) = erf(sqrt(x/2)) - sqrt(2x/pi) exp(-x/2).
double ChiSquare3Cdf(double x) {
  if (x <= 0.0) return 0.0;
  return std::erf(std::sqrt(x / 2.0)) - std::sqrt(2.0 * x / M_PI) * std::exp(-x / 2.0);
}

}  // namespace

absl::Status ValidateTrackerConfig(const TrackerConfig& c) {
  UAVTRACK_RETURN_IF_ERROR(ValidateMotion(c.motion()));
  UAVTRACK_RETURN_IF_ERROR(ValidateGating(c.gating()));
  UAVTRACK_RETURN_IF_ERROR(ValidateAssociation(c));
  UAVTRACK_RETURN_IF_ERROR(ValidateManagement(c.management()));
  UAVTRACK_RETURN_IF_ERROR(ValidateDormantReach(c));
  UAVTRACK_RETURN_IF_ERROR(ValidateCoastSigma(c));
  UAVTRACK_RETURN_IF_ERROR(
      CheckIntInRange("max_detections_per_step", c.max_detections_per_step(), 1, 10000000));
  return absl::OkStatus();
}

absl::StatusOr<TrackerConfig> LoadTrackerConfig(const std::string& path) {
  TrackerConfig config;
  UAVTRACK_RETURN_IF_ERROR(ReadProtoFile(path, &config));
  UAVTRACK_RETURN_IF_ERROR(WithPrefix(path, ValidateTrackerConfig(config)));
  return config;
}

double ChiSquare3Quantile(double probability) {
  // The CDF is monotone; bisection on [0, 200] (P(chi^2_3 > 200) < 1e-40).
  double lo = 0.0, hi = 200.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquare3Cdf(mid) < probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

absl::string_view AssociationMethodName(v1::AssociationMethod method) {
  switch (method) {
    case v1::ASSOCIATION_HUNGARIAN: return "hungarian";
    case v1::ASSOCIATION_JPDA: return "jpda";
    case v1::ASSOCIATION_JIPDA: return "jipda";
    case v1::ASSOCIATION_JIPDA_STAR: return "jipda_star";
  }
  return "unknown";
}

absl::StatusOr<v1::AssociationMethod> ParseAssociationMethod(absl::string_view name) {
  if (name == "hungarian") return v1::ASSOCIATION_HUNGARIAN;
  if (name == "jpda") return v1::ASSOCIATION_JPDA;
  if (name == "jipda") return v1::ASSOCIATION_JIPDA;
  if (name == "jipda_star") return v1::ASSOCIATION_JIPDA_STAR;
  return absl::InvalidArgumentError(
      absl::StrCat("association \"", name, "\": must be hungarian, jpda, jipda or jipda_star"));
}

}  // namespace uavtrack::config

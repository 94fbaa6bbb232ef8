#include "lib/config/tracker_config.h"

#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::config {
namespace {

using ::absl::StatusCode;
using testing_util::IsOk;
using testing_util::StatusIs;

TEST(TrackerConfigTest, DefaultsAreValid) {
  EXPECT_THAT(ValidateTrackerConfig(TrackerConfig()), IsOk());
}

TEST(TrackerConfigTest, ChiSquareQuantileMatchesTables) {
  // Chi-square with 3 dof: published quantiles (e.g. NIST/SEMATECH tables).
  EXPECT_NEAR(ChiSquare3Quantile(0.5), 2.365974, 1e-5);
  EXPECT_NEAR(ChiSquare3Quantile(0.9), 6.251389, 1e-5);
  EXPECT_NEAR(ChiSquare3Quantile(0.95), 7.814728, 1e-5);
  EXPECT_NEAR(ChiSquare3Quantile(0.99), 11.344867, 1e-5);
  EXPECT_NEAR(ChiSquare3Quantile(0.9999), 21.107513, 1e-4);
}

TEST(TrackerConfigTest, RejectsNonPositiveNoise) {
  TrackerConfig c;
  c.mutable_motion()->set_q_low(0.0);
  EXPECT_THAT(ValidateTrackerConfig(c), StatusIs(StatusCode::kInvalidArgument, "motion.q_low"));
  c = TrackerConfig();
  c.mutable_motion()->set_q_high(-1.0);
  EXPECT_THAT(ValidateTrackerConfig(c), StatusIs(StatusCode::kInvalidArgument, "motion.q_high"));
  c = TrackerConfig();
  c.mutable_motion()->set_measurement_sigma(0.0);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "motion.measurement_sigma"));
  c = TrackerConfig();
  c.mutable_motion()->set_q_med(std::nan(""));
  EXPECT_THAT(ValidateTrackerConfig(c), StatusIs(StatusCode::kInvalidArgument, "motion.q_med"));
}

TEST(TrackerConfigTest, RejectsANonStochasticTransition) {
  TrackerConfig c;
  for (double v : {0.8, 0.1, 0.1, 0.2, 0.6, 0.1, 0.0, 0.5, 0.5}) c.mutable_motion()->add_transition(v);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "motion.transition row 1 sums to 0.9"));
  c = TrackerConfig();
  for (double v : {1.2, -0.1, -0.1, 0.2, 0.7, 0.1, 0.0, 0.5, 0.5}) c.mutable_motion()->add_transition(v);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "motion.transition row 0[0]"));
  c = TrackerConfig();
  for (double v : {1.0, 0.0, 0.0}) c.mutable_motion()->add_transition(v);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "must have 9"));
  c = TrackerConfig();
  for (double v : {0.5, 0.5, 0.5}) c.mutable_motion()->add_initial_model_probabilities(v);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "initial_model_probabilities sums to 1.5"));
}

TEST(TrackerConfigTest, RejectsInconsistentLifeCycle) {
  TrackerConfig c;
  c.mutable_management()->set_confirm_hits(16);  // of a 15-step window
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "management.confirm_hits"));
  c = TrackerConfig();
  c.mutable_management()->set_resurrection_confirm_hits(16);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "management.resurrection_confirm_hits"));
  // The coast bound: 0 or at least 2 sqrt(3) 0.15 = 0.52 m.
  for (const double sigma : {-1.0, 0.01, 0.5}) {
    c = TrackerConfig();
    c.mutable_management()->set_max_coast_sigma(sigma);
    EXPECT_THAT(ValidateTrackerConfig(c), StatusIs(StatusCode::kInvalidArgument, "management.max_coast_sigma"))
        << sigma;
  }
  for (const double sigma : {0.0, 0.53, 3.0}) {
    c = TrackerConfig();
    c.mutable_management()->set_max_coast_sigma(sigma);
    EXPECT_THAT(ValidateTrackerConfig(c), IsOk()) << sigma;
  }
  c = TrackerConfig();
  c.mutable_management()->set_delete_after(0.5);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "management.delete_after"));
  c = TrackerConfig();
  c.mutable_gating()->set_gate_probability(1.0);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "gating.gate_probability"));
  c = TrackerConfig();
  c.mutable_jpda()->set_detection_probability(1.0);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "jpda.detection_probability"));
  c = TrackerConfig();
  c.mutable_jpda()->set_unresolved_distance(-1.0);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "jpda.unresolved_distance"));
  c = TrackerConfig();
  c.mutable_jpda()->set_unresolved_anchor_age(std::nan(""));
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "jpda.unresolved_anchor_age"));
  c = TrackerConfig();
  c.mutable_management()->set_dormant_after(0.0);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "management.dormant_after"));
  c = TrackerConfig();
  c.mutable_gating()->set_dormant_gate_probability(0.9);  // narrower than the 0.99 gate
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "gating.dormant_gate_probability"));
  c = TrackerConfig();
  c.mutable_gating()->set_max_dormant_distance(1.0);  // inside the 1.5 m separation
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument,
                       "must be >= management.min_initiation_separation"));
  c = TrackerConfig();
  c.mutable_gating()->set_dormant_extrapolation_horizon(-1.0);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "gating.dormant_extrapolation_horizon"));
  c = TrackerConfig();
  c.mutable_hungarian()->set_mahalanobis_weight(0.0);
  EXPECT_THAT(ValidateTrackerConfig(c),
              StatusIs(StatusCode::kInvalidArgument, "hungarian.mahalanobis_weight"));
  c = TrackerConfig();
  c.mutable_hungarian()->set_miss_cost(-1.0);
  EXPECT_THAT(ValidateTrackerConfig(c), StatusIs(StatusCode::kInvalidArgument, "hungarian.miss_cost"));
  c = TrackerConfig();
  c.set_association(static_cast<v1::AssociationMethod>(7));
  EXPECT_THAT(ValidateTrackerConfig(c), StatusIs(StatusCode::kInvalidArgument, "association"));
}

TEST(TrackerConfigTest, LoadsTextAndNamesTheFileOnError) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string good = dir + "/tracker.txtpb";
  std::ofstream(good) << "association: ASSOCIATION_HUNGARIAN\nmotion { q_high: 4.0 }\n";
  absl::StatusOr<TrackerConfig> loaded = LoadTrackerConfig(good);
  ASSERT_THAT(loaded, IsOk());
  EXPECT_EQ(loaded->association(), v1::ASSOCIATION_HUNGARIAN);
  EXPECT_DOUBLE_EQ(loaded->motion().q_high(), 4.0);
  EXPECT_DOUBLE_EQ(loaded->motion().q_low(), 0.3);

  const std::string bad = dir + "/bad.txtpb";
  std::ofstream(bad) << "motion { q_low: -1 }\n";
  EXPECT_THAT(LoadTrackerConfig(bad), StatusIs(StatusCode::kInvalidArgument, bad + ": motion.q_low"));
  const std::string unknown = dir + "/unknown.json";
  std::ofstream(unknown) << "{\"motion\": {\"q_lo\": 1}}";
  EXPECT_THAT(LoadTrackerConfig(unknown), StatusIs(StatusCode::kInvalidArgument, "q_lo"));
}

}  // namespace
}  // namespace uavtrack::config

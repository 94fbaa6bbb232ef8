#include "lib/track/jpda_associator.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::track {
namespace {

using testing_util::IsOk;

Hypothesis Pair(int track, int detection, double log_likelihood) {
  Hypothesis h;
  h.track = track;
  h.detection = detection;
  h.log_likelihood = log_likelihood;
  h.mahalanobis_squared = 1.0;
  return h;
}

TEST(JpdaAssociatorTest, WeightsAreDetectionLikelihoodRatiosAndMissesArePdPg) {
  v1::JpdaConfig config;
  config.set_detection_probability(0.7);
  config.set_clutter_density(1e-3);
  HypothesisTable table;
  table.tracks = 2;
  table.detections = 2;
  table.gate_probability = {0.99, 0.9999};
  table.gated = {Pair(0, 1, std::log(2.0)), Pair(1, 0, std::log(0.5))};
  const assign::JpdaProblem p = JpdaAssociator::MakeProblem(table, config);
  EXPECT_NEAR(p.weight(0, 1), 0.7 * 2.0 / 1e-3, 1e-9);
  EXPECT_NEAR(p.weight(1, 0), 0.7 * 0.5 / 1e-3, 1e-9);
  EXPECT_EQ(p.weight(0, 0), 0.0);
  EXPECT_EQ(p.weight(1, 1), 0.0);
  EXPECT_NEAR(p.miss(0), 1.0 - 0.7 * 0.99, 1e-15);
  EXPECT_NEAR(p.miss(1), 1.0 - 0.7 * 0.9999, 1e-15);
}

TEST(JpdaAssociatorTest, OneTrackOneDetectionMatchesTheClosedForm) {
  // One track, one detection: beta_1 = w / (w + miss), w = P_D N / lambda.
  v1::JpdaConfig config;
  config.set_detection_probability(0.6);
  config.set_clutter_density(0.01);
  HypothesisTable table;
  table.tracks = 1;
  table.detections = 1;
  table.gate_probability = {0.99};
  table.gated = {Pair(0, 0, std::log(0.05))};
  absl::StatusOr<Association> a = JpdaAssociator(config).Associate(table);
  ASSERT_THAT(a, IsOk());
  const double w = 0.6 * 0.05 / 0.01, miss = 1.0 - 0.6 * 0.99;
  ASSERT_EQ(a->track_weights[0].size(), 1u);
  EXPECT_NEAR(a->track_weights[0][0].probability, w / (w + miss), 1e-12);
  EXPECT_NEAR(a->claimed[0], w / (w + miss), 1e-12);
}

TEST(JpdaAssociatorTest, ADetectionBetweenTwoTracksIsSplitBetweenThem) {
  v1::JpdaConfig config;
  HypothesisTable table;
  table.tracks = 2;
  table.detections = 1;
  table.gate_probability = {0.99, 0.99};
  table.gated = {Pair(0, 0, -1.0), Pair(1, 0, -1.0)};
  absl::StatusOr<Association> a = JpdaAssociator(config).Associate(table);
  ASSERT_THAT(a, IsOk());
  const double b0 = a->track_weights[0][0].probability;
  const double b1 = a->track_weights[1][0].probability;
  EXPECT_NEAR(b0, b1, 1e-12);
  EXPECT_GT(b0, 0.3);
  EXPECT_LT(b0, 0.5);
  EXPECT_NEAR(a->claimed[0], b0 + b1, 1e-12);
  EXPECT_LE(a->claimed[0], 1.0 + 1e-12);
  EXPECT_EQ(a->error_bound, 0.0);
}

TEST(JpdaAssociatorTest, UngatedDetectionsAreUnclaimed) {
  HypothesisTable table;
  table.tracks = 1;
  table.detections = 3;
  table.gate_probability = {0.99};
  table.gated = {Pair(0, 1, 0.0)};
  absl::StatusOr<Association> a = JpdaAssociator(v1::JpdaConfig()).Associate(table);
  ASSERT_THAT(a, IsOk());
  EXPECT_EQ(a->claimed[0], 0.0);
  EXPECT_GT(a->claimed[1], 0.9);
  EXPECT_EQ(a->claimed[2], 0.0);
}

}  // namespace
}  // namespace uavtrack::track

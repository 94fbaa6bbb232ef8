#include "lib/track/jpda_associator.h"

#include <cmath>
#include <random>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"
#include "tests/track/hypothesis_builders.h"

namespace uavtrack::track {
namespace {

using testing_util::IsOk;
using track_testing::Pair;

TEST(JpdaAssociatorTest, WeightsAreDetectionLikelihoodRatiosAndMissesArePdPg) {
  v1::JpdaConfig config;
  config.set_detection_probability(0.7);
  config.set_clutter_density(1e-3);
  HypothesisTable table;
  table.tracks = 2;
  table.detections = 2;
  table.gate_probability = {0.99, 0.9999};
  table.gated = {Pair(0, 1, std::log(2.0)), Pair(1, 0, std::log(0.5))};
  const std::vector<HypothesisCluster> clusters = ClusterHypotheses(table);
  // Track 0 - detection 1 and track 1 - detection 0 are separate clusters.
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].tracks, std::vector<int>{0});
  EXPECT_EQ(clusters[0].detections, std::vector<int>{1});
  const assign::JpdaProblem p0 = JpdaAssociator::MakeProblem(table, clusters[0], config);
  const assign::JpdaProblem p1 = JpdaAssociator::MakeProblem(table, clusters[1], config);
  ASSERT_EQ(p0.weight.rows(), 1);
  ASSERT_EQ(p0.weight.cols(), 1);
  EXPECT_NEAR(p0.weight(0, 0), 0.7 * 2.0 / 1e-3, 1e-9);
  EXPECT_NEAR(p1.weight(0, 0), 0.7 * 0.5 / 1e-3, 1e-9);
  EXPECT_NEAR(p0.miss(0), 1.0 - 0.7 * 0.99, 1e-15);
  EXPECT_NEAR(p1.miss(0), 1.0 - 0.7 * 0.9999, 1e-15);
}

TEST(JpdaAssociatorTest, MarginalsEqualEnumerationOnRandomTables) {
  // Whole random tables through the associator against enumeration of the
  // whole (dense) problem: clustering must not change anything.
  v1::JpdaConfig config;
  config.set_clutter_density(0.05);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 5, m = trial % 6;
    HypothesisTable table;
    table.tracks = n;
    table.detections = m;
    table.gate_probability.assign(n, 0.99);
    assign::JpdaProblem dense;
    dense.weight = Eigen::MatrixXd::Zero(n, m);
    dense.miss = Eigen::VectorXd::Constant(n, 1.0 - config.detection_probability() * 0.99);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < m; ++j) {
        if (u(rng) > 0.4) continue;
        const double ll = -6.0 * u(rng);
        table.gated.push_back(Pair(i, j, ll));
        dense.weight(i, j) = config.detection_probability() * std::exp(ll) / config.clutter_density();
      }
    }
    const assign::JpdaMarginals reference = assign::EnumerateJpdaMarginals(dense);
    absl::StatusOr<Association> a = JpdaAssociator(config).Associate(table);
    ASSERT_THAT(a, IsOk());
    Eigen::MatrixXd beta = Eigen::MatrixXd::Zero(n, m);
    for (int i = 0; i < n; ++i) {
      for (const DetectionWeight& w : a->track_weights[i]) beta(i, w.detection) = w.probability;
    }
    ASSERT_EQ(reference.beta.rows(), n);
    ASSERT_EQ(reference.beta.cols(), m);
    if (m > 0) {
      EXPECT_LT((beta - reference.beta).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    }
    for (int j = 0; j < m; ++j) {
      EXPECT_NEAR(a->claimed[j], reference.beta.col(j).sum(), 1e-9);
    }
  }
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

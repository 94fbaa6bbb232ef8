#include "lib/track/jipda_associator.h"

#include <cmath>
#include <functional>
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

HypothesisTable Table(int tracks, int detections) {
  HypothesisTable table;
  table.tracks = tracks;
  table.detections = detections;
  table.gate_probability.assign(tracks, 0.99);
  table.existence.assign(tracks, 0.5);
  table.detection_probability.assign(tracks, 0.6);
  table.clutter_density.assign(detections, 1e-2);
  return table;
}

Association MustAssociate(const HypothesisTable& table, bool best_permutation = false) {
  const JipdaAssociator associator(v1::JipdaConfig(), best_permutation);
  absl::StatusOr<Association> a = associator.Associate(table);
  EXPECT_THAT(a, IsOk());
  return a.ok() ? *a : Association{};
}

// IPDA's update (Musicki, Evans & Stankovic 1994, eq. 31): one track, its
// gated detections j with likelihoods g_j, clutter density lambda:
//   delta = P_D P_G - P_D sum_j g_j / lambda,  e' = (1 - delta) e / (1 - delta e).
TEST(JipdaAssociatorTest, OneTrackFollowsIpdaInClosedForm) {
  for (const int detections : {0, 1, 2}) {
    HypothesisTable table = Table(1, detections);
    table.existence = {0.3};
    table.detection_probability = {0.7};
    table.gate_probability = {0.95};
    table.clutter_density.assign(detections, 0.02);
    const double g[] = {3.0, 0.4};
    for (int j = 0; j < detections; ++j) table.gated.push_back(Pair(0, j, std::log(g[j])));
    double sum = 0.0;
    for (int j = 0; j < detections; ++j) sum += g[j] / 0.02;
    const double delta = 0.7 * 0.95 - 0.7 * sum;
    const double expected = (1.0 - delta) * 0.3 / (1.0 - delta * 0.3);
    const Association a = MustAssociate(table);
    ASSERT_EQ(a.existence.size(), 1u);
    EXPECT_NEAR(a.existence[0], expected, 1e-12) << detections << " detections";
    // Given existence, detection j has weight P_D g_j / lambda / (1 - delta).
    for (int j = 0; j < detections; ++j) {
      ASSERT_EQ(a.track_weights[0].size(), static_cast<size_t>(detections));
      EXPECT_NEAR(a.track_weights[0][j].probability, 0.7 * g[j] / 0.02 / (1.0 - delta), 1e-12);
    }
  }
}

// The reference: every joint event with each track's existence as an explicit
// variable. A track that does not exist (1 - e) or exists and is missed
// (e (1 - P_D P_G)) takes no detection; one that exists and is detected takes
// detection j with weight e P_D g_ij / lambda_j (the gate's truncation
// cancels P_G). Returns P(exists) and P(took j | exists) per track.
struct Brute {
  std::vector<double> existence;
  std::vector<std::vector<double>> weight;  // [track][detection]
};
Brute BruteForce(const HypothesisTable& table) {
  const int n = table.tracks, m = table.detections;
  std::vector<std::vector<double>> g(n, std::vector<double>(m, 0.0));
  for (const Hypothesis& h : table.gated) g[h.track][h.detection] = std::exp(h.log_likelihood);
  Brute out{std::vector<double>(n, 0.0), std::vector<std::vector<double>>(n, std::vector<double>(m, 0.0))};
  std::vector<int> state(n);  // -2 absent, -1 missed, j detection
  std::vector<char> used(m, 0);
  double total = 0.0;
  std::function<void(int, double)> visit = [&](int i, double w) {
    if (i == n) {
      total += w;
      for (int t = 0; t < n; ++t) {
        if (state[t] != -2) out.existence[t] += w;
        if (state[t] >= 0) out.weight[t][state[t]] += w;
      }
      return;
    }
    const double e = table.existence[i], pd = table.detection_probability[i], pg = table.gate_probability[i];
    state[i] = -2;
    visit(i + 1, w * (1.0 - e));
    state[i] = -1;
    visit(i + 1, w * e * (1.0 - pd * pg));
    for (int j = 0; j < m; ++j) {
      if (used[j] || g[i][j] <= 0.0) continue;
      used[j] = 1;
      state[i] = j;
      visit(i + 1, w * e * pd * g[i][j] / table.clutter_density[j]);
      used[j] = 0;
    }
  };
  visit(0, 1.0);
  for (int t = 0; t < n; ++t) {
    for (int j = 0; j < m; ++j) out.weight[t][j] /= out.existence[t];
    out.existence[t] /= total;
  }
  return out;
}

TEST(JipdaAssociatorTest, MatchesEnumerationWithExistenceOnRandomClusters) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % 4, m = 1 + (trial / 4) % 5;
    HypothesisTable table = Table(n, m);
    for (int i = 0; i < n; ++i) {
      table.existence[i] = 0.02 + 0.96 * u(rng);
      table.detection_probability[i] = 0.1 + 0.8 * u(rng);
      table.gate_probability[i] = 0.9 + 0.09 * u(rng);
      for (int j = 0; j < m; ++j) {
        if (u(rng) < 0.6) table.gated.push_back(Pair(i, j, std::log(0.05 + 5.0 * u(rng))));
      }
    }
    for (int j = 0; j < m; ++j) table.clutter_density[j] = 0.01 + u(rng);
    const Brute expected = BruteForce(table);
    const Association a = MustAssociate(table);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(a.existence[i], expected.existence[i], 1e-12) << "trial " << trial << " track " << i;
      std::vector<double> weight(m, 0.0);
      for (const DetectionWeight& w : a.track_weights[i]) weight[w.detection] = w.probability;
      for (int j = 0; j < m; ++j) EXPECT_NEAR(weight[j], expected.weight[i][j], 1e-12);
    }
  }
}

TEST(JipdaAssociatorTest, ClaimedIsTheJointProbabilityOfSomeTrack) {
  HypothesisTable table = Table(2, 1);
  table.gated = {Pair(0, 0, std::log(2.0)), Pair(1, 0, std::log(1.0))};
  const Brute expected = BruteForce(table);
  const Association a = MustAssociate(table);
  const double joint = expected.existence[0] * expected.weight[0][0] + expected.existence[1] * expected.weight[1][0];
  EXPECT_NEAR(a.claimed[0], joint, 1e-12);
}

TEST(JipdaAssociatorTest, HigherClutterDensityGivesLessExistence) {
  HypothesisTable table = Table(1, 1);
  table.gated = {Pair(0, 0, std::log(1.0))};
  table.clutter_density = {1e-3};
  const double sparse = MustAssociate(table).existence[0];
  table.clutter_density = {10.0};
  const double dense = MustAssociate(table).existence[0];
  EXPECT_GT(sparse, 0.99);
  EXPECT_LT(dense, 0.5);
}

TEST(JipdaAssociatorTest, AMissCostsLessExistenceWhereDetectionIsUnlikely) {
  HypothesisTable table = Table(1, 0);
  table.existence = {0.9};
  table.detection_probability = {0.9};
  const double near = MustAssociate(table).existence[0];
  table.detection_probability = {0.2};
  const double far = MustAssociate(table).existence[0];
  EXPECT_LT(near, far);
  EXPECT_LT(far, 0.9);
}

// Two tracks, two detections, each pair equally likely: JIPDA splits each
// detection evenly between the tracks (both pulled to the mean). JIPDA*
// drops the permutation {0b, 1a} (a tie with {0a, 1b}, found second), so
// each track keeps almost only one detection. Per-event weights: a miss
// 1 - 0.9 * 0.6 * 0.99, a pair 0.9 * 0.6 / 0.01 = 54; the single-detection
// events (different sets) all stay.
TEST(JipdaAssociatorTest, BestPermutationKeepsTwoCloseTracksApart) {
  HypothesisTable table = Table(2, 2);
  table.existence = {0.9, 0.9};
  table.gated = {Pair(0, 0, 0.0), Pair(0, 1, 0.0), Pair(1, 0, 0.0), Pair(1, 1, 0.0)};
  const Association all = MustAssociate(table, false);
  EXPECT_NEAR(all.track_weights[0][0].probability, all.track_weights[0][1].probability, 1e-12);
  const Association star = MustAssociate(table, true);
  const double miss = 1.0 - 0.9 * 0.6 * 0.99, pair = 54.0;
  const double total = miss * miss + 4.0 * pair * miss + pair * pair;
  const double existence = star.existence[0];
  ASSERT_EQ(star.track_weights[0].size(), 2u);
  ASSERT_EQ(star.track_weights[1].size(), 2u);
  EXPECT_NEAR(star.track_weights[0][0].probability * existence, (pair * miss + pair * pair) / total, 1e-12);
  EXPECT_NEAR(star.track_weights[0][1].probability * existence, pair * miss / total, 1e-12);
  EXPECT_NEAR(star.track_weights[1][1].probability * star.existence[1], (pair * miss + pair * pair) / total, 1e-12);
  EXPECT_GT(star.track_weights[0][0].probability, 0.95);
  EXPECT_EQ(star.unpruned_clusters, 0);
}

TEST(JipdaAssociatorTest, RefusesATableWithoutExistence) {
  HypothesisTable table;
  table.tracks = 1;
  table.detections = 1;
  table.gate_probability = {0.99};
  table.gated = {Pair(0, 0, 0.0)};
  const JipdaAssociator associator(v1::JipdaConfig(), false);
  EXPECT_FALSE(associator.Associate(table).ok());
  table.existence = {1.0};
  table.detection_probability = {0.5};
  table.clutter_density = {1e-4};
  EXPECT_FALSE(associator.Associate(table).ok());  // existence 1 leaves a miss no weight
}

}  // namespace
}  // namespace uavtrack::track

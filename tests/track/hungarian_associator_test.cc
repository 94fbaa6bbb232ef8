#include "lib/track/hungarian_associator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::track {
namespace {

using ::absl::StatusCode;
using testing_util::IsOk;
using testing_util::StatusIs;

// A table with each pair gated with probability `density` and random
// statistics.
HypothesisTable RandomTable(int tracks, int detections, double density, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  HypothesisTable table;
  table.tracks = tracks;
  table.detections = detections;
  table.gate_probability.assign(tracks, 0.99);
  for (int i = 0; i < tracks; ++i) {
    for (int j = 0; j < detections; ++j) {
      if (u(rng) >= density) continue;
      Hypothesis h;
      h.track = i;
      h.detection = j;
      h.mahalanobis_squared = 11.0 * u(rng);
      h.log_likelihood = -h.mahalanobis_squared / 2.0;
      h.anchor_distance = 3.0 * u(rng);
      h.velocity_mismatch = 5.0 * u(rng);
      table.gated.push_back(h);
    }
  }
  return table;
}

// Every partial matching of the gated pairs: track i takes nothing (at
// `miss`) or a free gated detection. Returns the least total cost.
double BruteForce(const std::vector<std::vector<std::pair<int, double>>>& options, size_t i,
                  std::vector<bool>& taken, double miss) {
  if (i == options.size()) return 0.0;
  double best = miss + BruteForce(options, i + 1, taken, miss);
  for (const auto& [j, c] : options[i]) {
    if (taken[j]) continue;
    taken[j] = true;
    best = std::min(best, c + BruteForce(options, i + 1, taken, miss));
    taken[j] = false;
  }
  return best;
}

TEST(HungarianAssociatorTest, OptimalOnEveryShapeUpToSixBySix) {
  v1::HungarianConfig config;
  HungarianAssociator associator(config);
  std::mt19937_64 rng(20261214);
  int checked = 0;
  for (int n = 0; n <= 6; ++n) {
    for (int m = 0; m <= 6; ++m) {
      for (int trial = 0; trial < 25; ++trial) {
        const double density = (trial % 5 + 1) / 5.0;
        const HypothesisTable table = RandomTable(n, m, density, rng);
        std::vector<std::vector<std::pair<int, double>>> options(n);
        // Costs here span 0-11; a miss at 4 makes both choices happen.
        for (const Hypothesis& h : table.gated) {
          options[h.track].push_back({h.detection, HungarianAssociator::PairCost(h, config)});
        }
        std::vector<bool> taken(m, false);
        const double best = BruteForce(options, 0, taken, config.miss_cost());

        absl::StatusOr<Association> a = associator.Associate(table);
        ASSERT_THAT(a, IsOk());
        int pairs = 0;
        double cost = config.miss_cost() * n;
        std::vector<int> uses(m, 0);
        for (int i = 0; i < n; ++i) {
          ASSERT_LE(a->track_weights[i].size(), 1u);
          for (const DetectionWeight& w : a->track_weights[i]) {
            EXPECT_EQ(w.probability, 1.0);
            ++uses[w.detection];
            ++pairs;
            bool gated = false;
            for (const auto& [j, c] : options[i]) {
              if (j == w.detection) {
                gated = true;
                cost += c - config.miss_cost();
              }
            }
            EXPECT_TRUE(gated) << "assigned a pair outside the gate";
          }
        }
        for (int j = 0; j < m; ++j) {
          EXPECT_LE(uses[j], 1);
          EXPECT_EQ(a->claimed[j], uses[j]);
        }
        EXPECT_LE(pairs, std::min(n, m));
        EXPECT_NEAR(cost, best, 1e-9) << n << "x" << m << " trial " << trial;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 7 * 7 * 25);
}

TEST(HungarianAssociatorTest, CostCombinesTheThreeTermsWithTheirWeights) {
  v1::HungarianConfig config;
  config.set_mahalanobis_weight(2.0);
  config.set_anchor_weight(0.5);
  config.set_velocity_weight(0.1);
  Hypothesis h;
  h.mahalanobis_squared = 9.0;  // d = 3
  h.anchor_distance = 4.0;
  h.velocity_mismatch = 10.0;
  EXPECT_DOUBLE_EQ(HungarianAssociator::PairCost(h, config), 2.0 * 3.0 + 0.5 * 4.0 + 0.1 * 10.0);
}

TEST(HungarianAssociatorTest, AnchorDecidesBetweenEquallyLikelyDetections) {
  // Two tracks, two detections, equal Mahalanobis distances: the anchor
  // terms make the crossed assignment the cheaper one.
  v1::HungarianConfig config;
  HypothesisTable table;
  table.tracks = 2;
  table.detections = 2;
  table.gate_probability = {0.99, 0.99};
  auto pair = [](int i, int j, double anchor) {
    Hypothesis h;
    h.track = i;
    h.detection = j;
    h.mahalanobis_squared = 1.0;
    h.anchor_distance = anchor;
    return h;
  };
  table.gated = {pair(0, 0, 2.0), pair(0, 1, 0.2), pair(1, 0, 0.2), pair(1, 1, 2.0)};
  absl::StatusOr<Association> a = HungarianAssociator(config).Associate(table);
  ASSERT_THAT(a, IsOk());
  EXPECT_EQ(a->track_weights[0][0].detection, 1);
  EXPECT_EQ(a->track_weights[1][0].detection, 0);
}

TEST(HungarianAssociatorTest, ATrackDoesNotTakeClutterToHandItsDetectionToANeighbour) {
  // Track 0 gates detection 0 closely (d^2 0.01) and clutter detection 1 at
  // its gate edge (d^2 11); track 1, which missed this scan, gates only
  // detection 0, at its gate edge. Two pairs (0-1, 1-0) would cost
  // 3.3 + 3.3 = 6.6; one pair and a miss (0-0, 1 missed) 0.1 + 4 = 4.1.
  v1::HungarianConfig config;
  HypothesisTable table;
  table.tracks = 2;
  table.detections = 2;
  table.gate_probability = {0.99, 0.99};
  auto pair = [](int i, int j, double d2) {
    Hypothesis h;
    h.track = i;
    h.detection = j;
    h.mahalanobis_squared = d2;
    return h;
  };
  table.gated = {pair(0, 0, 0.01), pair(0, 1, 11.0), pair(1, 0, 11.0)};
  absl::StatusOr<Association> a = HungarianAssociator(config).Associate(table);
  ASSERT_THAT(a, IsOk());
  ASSERT_EQ(a->track_weights[0].size(), 1u);
  EXPECT_EQ(a->track_weights[0][0].detection, 0);
  EXPECT_TRUE(a->track_weights[1].empty());
  EXPECT_EQ(a->claimed[1], 0.0);
}

TEST(HungarianAssociatorTest, RejectsAMalformedTable) {
  HungarianAssociator associator{v1::HungarianConfig()};
  HypothesisTable table;
  table.tracks = 1;
  table.detections = 1;
  table.gate_probability = {0.99};
  Hypothesis h;
  h.detection = 3;
  table.gated = {h};
  EXPECT_THAT(associator.Associate(table), StatusIs(StatusCode::kInvalidArgument, "out of range"));
  table.gated[0].detection = 0;
  table.gated[0].mahalanobis_squared = std::nan("");
  EXPECT_THAT(associator.Associate(table), StatusIs(StatusCode::kInvalidArgument, "non-finite"));
  table.gated[0].mahalanobis_squared = 1.0;
  table.gate_probability.clear();
  EXPECT_THAT(associator.Associate(table),
              StatusIs(StatusCode::kInvalidArgument, "gate probabilities"));
}

}  // namespace
}  // namespace uavtrack::track

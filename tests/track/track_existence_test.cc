#include "lib/track/track_existence.h"

#include <cmath>

#include "gtest/gtest.h"

namespace uavtrack::track {
namespace {

v1::JipdaConfig Chain(double survival, double hide, double reappear) {
  v1::JipdaConfig config;
  config.set_survival_per_second(survival);
  config.set_hide_rate(hide);
  config.set_reappear_rate(reappear);
  return config;
}

TEST(TrackExistenceTest, PredictionIsTheMarkovChainInClosedForm) {
  const v1::JipdaConfig config = Chain(0.9, 0.5, 2.0);
  const Existence e = PredictExistence({0.6, 0.2}, 0.1, config);
  const double s = std::pow(0.9, 0.1), h = 1.0 - std::exp(-0.05), r = 1.0 - std::exp(-0.2);
  EXPECT_NEAR(e.visible, s * (0.6 * (1 - h) + 0.2 * r), 1e-15);
  EXPECT_NEAR(e.hidden, s * (0.2 * (1 - r) + 0.6 * h), 1e-15);
  // Mass moves between the existing states; only survival removes it.
  EXPECT_NEAR(e.total(), s * 0.8, 1e-15);
}

TEST(TrackExistenceTest, WithoutAHiddenStateItIsPlainIpda) {
  const v1::JipdaConfig config = Chain(0.99, 0.0, 0.0);
  const Existence e = PredictExistence({0.7, 0.0}, 0.1, config);
  EXPECT_EQ(e.hidden, 0.0);
  // A miss: IPDA's e' = (1 - P_D P_G) e / (1 - P_D P_G e), all visible.
  const double d = 0.6 * 0.99;
  const double visible = (1 - d) * e.visible / (1 - d * e.visible);
  const Existence after = UpdateExistence(e, visible, 0.0, 0.6, 0.99);
  EXPECT_EQ(after.hidden, 0.0);
  EXPECT_NEAR(after.total(), visible, 1e-15);
}

// The posterior sums to one over the three states: visible (JIPDA's),
// hidden, and not existing, which keeps its prior share of the miss.
TEST(TrackExistenceTest, AMissMovesBeliefTowardsHiddenAndAHitAwayFromIt) {
  const Existence prior{0.7, 0.2};
  const double pd = 0.6, pg = 0.99, d = pd * pg;
  const double no_detection = 1.0 - prior.visible * d;
  const double visible_after_miss = prior.visible * (1 - d) / no_detection;
  const Existence missed = UpdateExistence(prior, visible_after_miss, 0.0, pd, pg);
  EXPECT_NEAR(missed.hidden, prior.hidden / no_detection, 1e-15);
  const double absent = (1.0 - prior.total()) / no_detection;
  EXPECT_NEAR(missed.total() + absent, 1.0, 1e-15);
  EXPECT_GT(missed.hidden / missed.total(), prior.hidden / prior.total());
  // A certain detection: the target exists and is visible.
  const Existence hit = UpdateExistence(prior, 0.999, 1.0, pd, pg);
  EXPECT_NEAR(hit.hidden, (1 - 0.999) * prior.hidden / no_detection, 1e-15);
  EXPECT_LT(hit.hidden, 1e-3);
}

// A run of misses: with a hidden state existence stays up longer than
// without, and still falls.
TEST(TrackExistenceTest, TheHiddenStateCarriesExistenceThroughAGap) {
  const double pd = 0.5, pg = 0.99;
  auto after_gap = [&](const v1::JipdaConfig& config, int misses) {
    Existence e{0.95, 0.0};
    for (int k = 0; k < misses; ++k) {
      e = PredictExistence(e, 0.1, config);
      const double visible = e.visible * (1 - pd * pg) / (1 - e.visible * pd * pg);
      e = UpdateExistence(e, visible, 0.0, pd, pg);
    }
    return e.total();
  };
  const double plain = after_gap(Chain(0.99, 0.0, 0.0), 10);
  const double hidden = after_gap(Chain(0.99, 0.1, 3.0), 10);
  EXPECT_GT(hidden, plain);
  EXPECT_LT(after_gap(Chain(0.99, 0.1, 3.0), 100), 0.01);
}

}  // namespace
}  // namespace uavtrack::track

// The two things JIPDA learns online: P_D by range and the clutter map.
#include <cmath>
#include <random>

#include "gtest/gtest.h"
#include "lib/track/clutter_map.h"
#include "lib/track/range_detection_probability.h"

namespace uavtrack::track {
namespace {

TEST(RangeDetectionProbabilityTest, PriorFallsWithRangeSquared) {
  v1::JipdaConfig config;
  config.set_prior_detection_probability(0.6);
  config.set_reference_range(17.5);  // a bin centre with 5 m bins
  config.set_min_detection_probability(1e-6);
  config.set_max_detection_probability(0.999);
  const RangeDetectionProbability pd(config);
  EXPECT_NEAR(pd.Prior(17.5), 0.6, 1e-12);
  // Mean returns mu (r_ref / r)^2 with 1 - e^-mu = 0.6.
  const double mu = -std::log(0.4);
  EXPECT_NEAR(pd.Prior(37.0), 1.0 - std::exp(-mu * std::pow(17.5 / 37.5, 2)), 1e-12);
  EXPECT_GT(pd.Prior(7.0), pd.Prior(17.0));
  EXPECT_EQ(pd.At(30.0), pd.Prior(30.0));  // nothing observed yet
}

TEST(RangeDetectionProbabilityTest, LearnsTheObservedRatePerBin) {
  v1::JipdaConfig config;
  const RangeDetectionProbability prior(config);
  RangeDetectionProbability pd(config);
  std::mt19937_64 rng(5);
  std::bernoulli_distribution far(0.25), near(0.8);
  for (int k = 0; k < 5000; ++k) {
    pd.Observe(31.0, 1.0, far(rng) ? 1.0 : 0.0);
    pd.Observe(8.0, 1.0, near(rng) ? 1.0 : 0.0);
  }
  EXPECT_NEAR(pd.At(32.0), 0.25, 0.04);
  EXPECT_NEAR(pd.At(9.0), 0.8, 0.04);
  EXPECT_EQ(pd.At(52.0), prior.At(52.0));  // other bins untouched
}

TEST(RangeDetectionProbabilityTest, FollowsAChangeWithinItsMemory) {
  v1::JipdaConfig config;
  config.set_detection_memory_steps(500);
  RangeDetectionProbability pd(config);
  for (int k = 0; k < 5000; ++k) pd.Observe(20.0, 1.0, 0.9);
  for (int k = 0; k < 2000; ++k) pd.Observe(20.0, 1.0, 0.2);
  EXPECT_NEAR(pd.At(20.0), 0.2, 0.05);
}

TEST(RangeDetectionProbabilityTest, StaysInItsBounds) {
  v1::JipdaConfig config;
  RangeDetectionProbability pd(config);
  for (int k = 0; k < 5000; ++k) pd.Observe(3.0, 1.0, 1.0);
  EXPECT_EQ(pd.At(3.0), config.max_detection_probability());
  for (int k = 0; k < 5000; ++k) pd.Observe(45.0, 1.0, 0.0);
  EXPECT_EQ(pd.At(45.0), config.min_detection_probability());
}

TEST(ClutterMapTest, ARecurringPlaceGetsItsRateAndOthersTheFloor) {
  v1::JipdaConfig config;
  ClutterMap map(config);
  const Eigen::Vector3d tree(10.3, -4.1, 2.0), sky(30.0, 30.0, 20.0);
  std::mt19937_64 rng(2);
  std::bernoulli_distribution flicker(0.3);
  for (int k = 0; k < 3000; ++k) {
    if (flicker(rng)) map.Add(tree, 1.0);
    map.EndStep();
  }
  const double volume = std::pow(config.clutter_cell(), 3);
  EXPECT_NEAR(map.Density(tree) * volume, 0.3, 0.06);
  EXPECT_EQ(map.Density(sky), config.min_clutter_density());
}

TEST(ClutterMapTest, TheRateIsRightFromTheFirstSteps) {
  v1::JipdaConfig config;
  ClutterMap map(config);
  const Eigen::Vector3d p(1.0, 1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    map.Add(p, 0.5);
    map.EndStep();
  }
  EXPECT_NEAR(map.Density(p) * std::pow(config.clutter_cell(), 3), 0.5, 0.01);
}

TEST(ClutterMapTest, ClutterThatStopsIsForgotten) {
  v1::JipdaConfig config;
  config.set_clutter_memory_steps(100);
  config.set_min_clutter_density(1e-9);  // the floor would hide the decay
  ClutterMap map(config);
  const Eigen::Vector3d car(5.0, 5.0, 0.5);
  for (int k = 0; k < 500; ++k) {
    map.Add(car, 1.0);
    map.EndStep();
  }
  const double busy = map.Density(car);
  for (int k = 0; k < 1000; ++k) map.EndStep();
  EXPECT_LT(map.Density(car), 0.05 * busy);
}

TEST(ClutterMapTest, IsBoundedAndForgetsTheLeastUsedCell) {
  v1::JipdaConfig config;
  config.set_max_clutter_cells(8);
  ClutterMap map(config);
  const Eigen::Vector3d busy(0.5, 0.5, 0.5);
  for (int k = 0; k < 100; ++k) {
    map.Add(busy, 1.0);
    map.Add(Eigen::Vector3d(10.0 * (k + 1), 0.0, 0.0), 0.1);
    map.EndStep();
  }
  EXPECT_EQ(map.cells(), 8);
  EXPECT_GT(map.Density(busy), 10 * config.min_clutter_density());
}

}  // namespace
}  // namespace uavtrack::track

#include "lib/sim/scenario_stats.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavtrack::sim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::Pair;

// Two targets on the x axis, `separation` apart, the sensor at the origin.
SimFrame Frame(double separation, bool visible1, bool visible2, int returns1 = 1, int returns2 = 2) {
  SimFrame frame;
  frame.truth = {TargetTruth{0, 1, Eigen::Vector3d(10, 0, 0), visible1},
                 TargetTruth{0, 2, Eigen::Vector3d(10 + separation, 0, 0), visible2}};
  frame.returns_per_target = {returns1, returns2};
  return frame;
}

TEST(ScenarioStatsTest, CountsVisibilityReturnsAndRanges) {
  ScenarioStats stats;
  stats.Add(Frame(4.0, true, true, 1, 3));
  stats.Add(Frame(4.0, true, false, 2, 9));  // returns of a hidden target are not counted
  stats.Add(Frame(6.0, false, true, 0, 3));
  ASSERT_EQ(stats.targets().size(), 2u);
  const TargetStats& a = stats.targets()[0];
  EXPECT_EQ(a.target_id, 1);
  EXPECT_EQ(a.scans, 3);
  EXPECT_EQ(a.visible_scans, 2);
  EXPECT_THAT(a.returns_histogram, ElementsAre(Pair(1, 1), Pair(2, 1)));
  EXPECT_DOUBLE_EQ(a.mean_returns(), 1.5);
  EXPECT_DOUBLE_EQ(a.min_range_m, 10.0);
  const TargetStats& b = stats.targets()[1];
  EXPECT_THAT(b.returns_histogram, ElementsAre(Pair(3, 2)));
  EXPECT_DOUBLE_EQ(b.min_range_m, 14.0);
  EXPECT_DOUBLE_EQ(b.max_range_m, 16.0);
}

TEST(ScenarioStatsTest, GapsAreRunsOfHiddenScansBetweenVisibleOnes) {
  ScenarioStats stats;
  // Target 1: hidden, seen, 3 hidden, seen, 2 hidden (at the end: not a gap).
  for (const bool v : {false, true, false, false, false, true, false, false}) stats.Add(Frame(4.0, v, true));
  EXPECT_THAT(stats.targets()[0].gap_lengths_scans, ElementsAre(3));
  EXPECT_TRUE(stats.targets()[1].gap_lengths_scans.empty());
  EXPECT_THAT(stats.Format(), HasSubstr("1 visibility gaps of 0.3-0.3 s"));
}

TEST(ScenarioStatsTest, SeparationOfTheClosestPairAndItsApproaches) {
  ScenarioStats stats;
  for (const double d : {6.0, 2.0, 0.5, 0.4, 2.5, 0.8, 5.5}) stats.Add(Frame(d, true, true));
  const SeparationStats& s = stats.separation();
  EXPECT_EQ(s.scans, 7);
  EXPECT_NEAR(s.min_m, 0.4, 1e-12);
  EXPECT_NEAR(s.max_m, 6.0, 1e-12);
  EXPECT_EQ(s.scans_below_3m, 5);
  EXPECT_EQ(s.scans_above_5m, 2);
  EXPECT_EQ(s.approaches_within_1m, 2);  // 0.5, 0.4 is one approach; 0.8 another
  EXPECT_THAT(stats.Format(), HasSubstr("separation of the closest pair: 0.40-6.00 m"));
}

TEST(ScenarioStatsTest, OneTargetHasNoSeparation) {
  ScenarioStats stats;
  SimFrame frame = Frame(1.0, true, true);
  frame.truth.pop_back();
  frame.returns_per_target.pop_back();
  stats.Add(frame);
  EXPECT_EQ(stats.separation().scans, 0);
  EXPECT_THAT(stats.Format(), Not(HasSubstr("separation")));
}

TEST(ScenarioStatsTest, BinsReturnsPerVisibleScanAndCountsTheScansWithAReturn) {
  ScenarioStats stats;
  for (const int n : {0, 1, 1, 2, 3, 4, 5, 9, 0, 0}) stats.Add(Frame(4.0, true, true, n, 1));
  stats.Add(Frame(4.0, false, true, 7, 1));  // hidden: not counted
  const TargetStats& t = stats.targets()[0];
  EXPECT_THAT(t.binned_returns(), ElementsAre(3, 2, 1, 1, 1, 2));
  EXPECT_DOUBLE_EQ(t.hit_fraction(), 0.7);
  EXPECT_DOUBLE_EQ(stats.targets()[1].hit_fraction(), 1.0);
  EXPECT_EQ(TargetStats{}.hit_fraction(), 0.0);
  const std::string text = stats.Format();
  EXPECT_THAT(text, HasSubstr("target 1: returns per visible scan 0/1/2/3/4/5+: 3/2/1/1/1/2 "
                              "(30.0/20.0/10.0/10.0/10.0/20.0%), >= 1 return in 70.0% of 10 visible scans, "
                              "mean 2.50, range 10.0-10.0 m"));
  EXPECT_THAT(text, HasSubstr("all targets: returns per visible scan 0/1/2/3/4/5+: 3/13/1/1/1/2"));
  // The lines that were there before stay.
  EXPECT_THAT(text, HasSubstr("target 1: visible in 10 of 11 scans (90.9%), range 10.0-10.0 m, mean 2.50"));
}

TEST(ScenarioStatsTest, RangesAreFromTheTruePoseNotTheLoggedOne) {
  ScenarioStats stats;
  SimFrame frame = Frame(4.0, true, true);
  frame.sensor_pose.position = Eigen::Vector3d(5, 0, 0);  // a noisy log
  stats.Add(frame);
  EXPECT_DOUBLE_EQ(stats.targets()[0].min_range_m, 10.0);
}

}  // namespace
}  // namespace uavtrack::sim

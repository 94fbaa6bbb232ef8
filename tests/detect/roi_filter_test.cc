#include "lib/detect/roi_filter.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace uavtrack::detect {
namespace {

v1::RoiConfig TestRoiConfig() {
  v1::RoiConfig c;
  c.set_h_min(-5.0);
  c.set_r_max(30.0);
  c.set_r_excl(0.5);
  c.set_excl_half_height(0.3);
  return c;
}

const Eigen::Quaterniond kUpright = Eigen::Quaterniond::Identity();

TEST(RoiFilterTest, EachRuleDropsItsPointsAndCountsThem) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<LidarPoint> points = {
      {10, 0, 0, 1},      // kept
      {nan, 0, 0, 1},     // non-finite
      {0, inf, 0, 1},     // non-finite
      {0, 0, -inf, 1},    // non-finite
      {31, 0, 0, 1},      // beyond r_max
      {0.2f, 0.2f, 0.1f, 1},  // self return: 0.28 m off axis, 0.1 m high
      {5, 0, -6, 1},      // below the floor
      {0.2f, 0, 2.0f, 1}, // on the axis but above the cylinder: kept
      {0, 0, -4.9f, 1},   // just above the floor: kept
      {0, 0, 0, 0},       // no return
  };
  const RoiResult r = ApplyRoiFilter(TestRoiConfig(), points, kUpright);
  EXPECT_EQ(r.counts.no_return, 1);
  EXPECT_EQ(r.counts.non_finite, 3);
  EXPECT_EQ(r.counts.beyond_range, 1);
  EXPECT_EQ(r.counts.self_return, 1);
  EXPECT_EQ(r.counts.below_floor, 1);
  EXPECT_EQ(r.counts.kept, 3);
  ASSERT_EQ(r.points.size(), 3u);
  EXPECT_EQ(r.points[0], Eigen::Vector3f(10, 0, 0));
  EXPECT_EQ(r.points[1], Eigen::Vector3f(0.2f, 0, 2.0f));
  EXPECT_EQ(r.points[2], Eigen::Vector3f(0, 0, -4.9f));
}

TEST(RoiFilterTest, CountsAddUpToTheInput) {
  std::vector<LidarPoint> points;
  for (int i = 0; i < 1000; ++i) {
    const float a = 0.37f * i;
    points.push_back({std::cos(a) * 0.05f * i, std::sin(a) * 0.05f * i, 0.02f * (i % 400) - 6.0f, 0});
  }
  const RoiResult r = ApplyRoiFilter(TestRoiConfig(), points, kUpright);
  const RoiCounts& c = r.counts;
  EXPECT_EQ(c.non_finite + c.no_return + c.beyond_range + c.self_return + c.below_floor + c.kept, 1000);
  EXPECT_EQ(static_cast<int64_t>(r.points.size()), c.kept);
}

TEST(RoiFilterTest, HeightFollowsGravityForAnInvertedSensor) {
  // Upside down (180 degrees about x): sensor z points at the ground, so a
  // return at sensor z = +8 is 8 m below the sensor.
  const Eigen::Quaterniond inverted(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  const std::vector<LidarPoint> points = {{3, 0, 8, 0}, {3, 0, -8, 0}, {3, 0, 4, 0}};
  const RoiResult r = ApplyRoiFilter(TestRoiConfig(), points, inverted);
  EXPECT_EQ(r.counts.below_floor, 1);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.points[0], Eigen::Vector3f(3, 0, -8));  // 8 m above: kept
  EXPECT_EQ(r.points[1], Eigen::Vector3f(3, 0, 4));   // 4 m below: kept
  // Upright, the same points are judged the other way round.
  EXPECT_EQ(ApplyRoiFilter(TestRoiConfig(), points, kUpright).points[0], Eigen::Vector3f(3, 0, 8));
}

TEST(RoiFilterTest, MeanRangeCoversValidReturnsBeforeTheRules) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Ranges 10, 50 (beyond r_max, still a valid return), and a zero point
  // ("no return") and a NaN that do not count.
  const std::vector<LidarPoint> points = {{10, 0, 0, 0}, {0, 50, 0, 0}, {0, 0, 0, 0}, {nan, 0, 0, 0}};
  EXPECT_DOUBLE_EQ(ApplyRoiFilter(TestRoiConfig(), points, kUpright).mean_range, 30.0);
}

TEST(RoiFilterTest, NoReturnPointsAreDroppedEvenWithoutASelfCylinder) {
  // With r_excl = 0 the cylinder catches nothing; Livox's zero points must
  // still not reach the clustering (they would form a cluster at the sensor).
  v1::RoiConfig c = TestRoiConfig();
  c.set_r_excl(0.0);
  c.set_excl_half_height(0.0);
  const std::vector<LidarPoint> points(50, {0, 0, 0, 0});
  const RoiResult r = ApplyRoiFilter(c, points, kUpright);
  EXPECT_EQ(r.counts.no_return, 50);
  EXPECT_TRUE(r.points.empty());
}

TEST(RoiFilterTest, AllNonFiniteOrEmptyInputKeepsNothing) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<LidarPoint> points(100, {nan, nan, nan, nan});
  const RoiResult r = ApplyRoiFilter(TestRoiConfig(), points, kUpright);
  EXPECT_EQ(r.counts.non_finite, 100);
  EXPECT_TRUE(r.points.empty());
  EXPECT_EQ(r.mean_range, 0.0);
  EXPECT_TRUE(ApplyRoiFilter(TestRoiConfig(), {}, kUpright).points.empty());
}

}  // namespace
}  // namespace uavtrack::detect

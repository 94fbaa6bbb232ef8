#include "lib/sim/scenery.h"

#include <limits>

#include "gtest/gtest.h"
#include "lib/sim/triangle_wave.h"
#include "tests/testing/test_constants.h"

namespace uavtrack::sim {
namespace {

using testing_util::kInf;

// Straight down from 100 m: the height of the shape's top at (x, y).
double TopAt(const Shape& shape, double x, double y) {
  return 100.0 - Intersect(Ray{{x, y, 100}, {0, 0, -1}}, shape, 0, kInf).value();
}

TEST(SceneryTest, TriangleWaveRisesAndFalls) {
  EXPECT_DOUBLE_EQ(TriangleWave(0.0), 0.0);
  EXPECT_DOUBLE_EQ(TriangleWave(0.25), 0.5);
  EXPECT_DOUBLE_EQ(TriangleWave(0.5), 1.0);
  EXPECT_DOUBLE_EQ(TriangleWave(0.75), 0.5);
  EXPECT_DOUBLE_EQ(TriangleWave(1.0), 0.0);
  EXPECT_DOUBLE_EQ(TriangleWave(-0.25), 0.5);
  EXPECT_NEAR(TriangleWave(7.1), 0.2, 1e-12);
}

TEST(SceneryTest, ThingsStandOnTheGround) {
  EXPECT_DOUBLE_EQ(TopAt(Ground(), 3, 4), 0.0);
  const Box building = Building({10, 0}, {2, 3}, 12.0);
  EXPECT_DOUBLE_EQ(TopAt(building, 11.9, 2.9), 12.0);
  EXPECT_DOUBLE_EQ(building.center.z() - building.half_extents.z(), 0.0);
  EXPECT_DOUBLE_EQ(TopAt(Pole({1, 1}, 8.0), 1, 1), 8.0);
  EXPECT_DOUBLE_EQ(TopAt(Pedestrian({-2, 3}), -2.2, 3), 1.75);
  EXPECT_FALSE(Intersect(Ray{{-2.3, 3, 100}, {0, 0, -1}}, Pedestrian({-2, 3}), 0, kInf));
}

TEST(SceneryTest, ATreeIsATrunkUnderACrown) {
  const std::vector<Shape> tree = Tree({5, 5}, 3.0, 2.0);
  ASSERT_EQ(tree.size(), 2u);
  // The crown's top: trunk height plus 2/3 + 1 crown radius.
  EXPECT_NEAR(TopAt(tree[1], 5, 5), 3.0 + 2.0 * (2.0 / 3.0 + 1.0), 1e-12);
  // Its bottom hides the trunk's top.
  const double crown_bottom = Intersect(Ray{{5, 5, -1}, {0, 0, 1}}, tree[1], 0, kInf).value() - 1.0;
  EXPECT_LT(crown_bottom, TopAt(tree[0], 5, 5));
}

TEST(SceneryTest, AWalkerPacesBackAndForth) {
  const Walk walk{{0, 0}, {12, 0}, 1.2};  // 10 s each way
  EXPECT_EQ(walk.PositionAt(0), Eigen::Vector2d(0, 0));
  EXPECT_TRUE(walk.PositionAt(5).isApprox(Eigen::Vector2d(6, 0)));
  EXPECT_TRUE(walk.PositionAt(10).isApprox(Eigen::Vector2d(12, 0)));
  EXPECT_TRUE(walk.PositionAt(15).isApprox(Eigen::Vector2d(6, 0)));
  EXPECT_LT(walk.PositionAt(20).norm(), 1e-12);
  const Walk standing{{3, 4}, {3, 4}, 1.2};
  EXPECT_EQ(standing.PositionAt(7), Eigen::Vector2d(3, 4));
}

}  // namespace
}  // namespace uavtrack::sim

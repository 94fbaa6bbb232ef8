#include "lib/sim/family_layout.h"

#include <cmath>

#include "gtest/gtest.h"

namespace uavtrack::sim {
namespace {

Footprint Rect(double x, double y, double hx, double hy, double yaw = 0.0) {
  return Footprint{{x, y}, {hx, hy}, yaw};
}

Footprint Disc(double x, double y, double r, double bottom = 0.0, double top = 10.0) {
  return Footprint{{x, y}, {0.0, 0.0}, 0.0, r, bottom, top};
}

TEST(FamilyLayoutTest, HorizontalDistanceOfRectanglesAndDiscs) {
  EXPECT_DOUBLE_EQ(HorizontalDistance(Rect(0, 0, 1, 1), Rect(5, 0, 1, 1)), 3.0);
  EXPECT_DOUBLE_EQ(HorizontalDistance(Rect(0, 0, 1, 1), Rect(5, 5, 1, 1)), std::hypot(3.0, 3.0));
  EXPECT_EQ(HorizontalDistance(Rect(0, 0, 1, 1), Rect(1.5, 0, 1, 1)), 0.0);  // overlap
  EXPECT_EQ(HorizontalDistance(Rect(0, 0, 3, 0.1), Rect(0, 0, 0.1, 3)), 0.0);  // a cross: no corner inside
  EXPECT_DOUBLE_EQ(HorizontalDistance(Disc(0, 0, 1), Disc(4, 0, 1.5)), 1.5);
  EXPECT_NEAR(HorizontalDistance(Rect(0, 0, 1, 1), Disc(3, 0, 0.5)), 1.5, 1e-12);
  // A square turned 45 degrees reaches sqrt(2) along x.
  EXPECT_NEAR(HorizontalDistance(Rect(0, 0, 1, 1, M_PI / 4), Rect(3, 0, 0.5, 0.5)), 2.5 - std::sqrt(2.0), 1e-12);
  // Parallel long rectangles side by side, turned: their gap.
  EXPECT_NEAR(HorizontalDistance(Rect(0, 0, 10, 0.15, 0.3), Rect(-2 * std::sin(0.3), 2 * std::cos(0.3), 10, 0.15, 0.3)),
              1.7, 1e-12);
}

TEST(FamilyLayoutTest, IsFreeKeepsClearanceOnlyWhereHeightsMeet) {
  SiteLayout layout;
  layout.Add(Disc(0, 0, 1, /*bottom=*/8.0, /*top=*/9.0));  // something flying 8-9 m up
  EXPECT_EQ(layout.size(), 1);
  EXPECT_TRUE(layout.IsFree(Disc(0, 0, 1, 0.0, 5.0), 2.0));    // a 5 m tree under it, 3 m below
  EXPECT_FALSE(layout.IsFree(Disc(0, 0, 1, 0.0, 7.0), 2.0));   // a 7 m one comes within 2 m
  EXPECT_TRUE(layout.IsFree(Disc(5, 0, 1, 0.0, 12.0), 2.0));   // 3 m away horizontally
  EXPECT_FALSE(layout.IsFree(Disc(3.5, 0, 1, 0.0, 12.0), 2.0));
}

}  // namespace
}  // namespace uavtrack::sim

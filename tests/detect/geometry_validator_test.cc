#include "lib/detect/geometry_validator.h"

#include "gtest/gtest.h"

namespace uavtrack::detect {
namespace {

ClusterShape Shape(int count, double extent) {
  ClusterShape s;
  s.count = count;
  s.extent = Eigen::Vector3d(0.1, extent, 0.05);
  return s;
}

TEST(GeometryValidatorTest, PointCountBoundsAreInclusive) {
  v1::GeometryConfig c;
  c.set_n_min(2);
  c.set_n_max(10);
  c.set_e_max(1.0);
  EXPECT_FALSE(PassesGeometry(c, Shape(1, 0.2)));
  EXPECT_TRUE(PassesGeometry(c, Shape(2, 0.2)));
  EXPECT_TRUE(PassesGeometry(c, Shape(10, 0.2)));
  EXPECT_FALSE(PassesGeometry(c, Shape(11, 0.2)));
}

TEST(GeometryValidatorTest, LargestExtentMustBeStrictlyBelowEMax) {
  v1::GeometryConfig c;
  c.set_e_max(0.5);
  EXPECT_TRUE(PassesGeometry(c, Shape(3, 0.49)));
  EXPECT_FALSE(PassesGeometry(c, Shape(3, 0.5)));
  EXPECT_FALSE(PassesGeometry(c, Shape(3, 2.0)));
}

TEST(GeometryValidatorTest, DisabledLayerPassesEverything) {
  v1::GeometryConfig c;
  c.set_enabled(false);
  EXPECT_TRUE(PassesGeometry(c, Shape(100000, 50.0)));
}

}  // namespace
}  // namespace uavtrack::detect

#include "lib/detect/geometry_validator.h"

#include <vector>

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

namespace uavtrack::detect {
namespace {

TEST(ClearanceTest, CountsOnlyOtherClustersReturnsWithinTheRadius) {
  v1::GeometryConfig c;
  c.set_clearance(2.0);
  c.set_max_foreign(2);
  // Cluster 0 at the origin (two points); others at 1.5 m (inside), 1.9 m
  // (inside), 2.5 m (outside); noise (-1) counts like any other return.
  const std::vector<Eigen::Vector3f> points = {{0, 0, 0}, {0.1f, 0, 0}, {1.5f, 0, 0}, {0, 1.9f, 0}, {0, 0, 2.5f}};
  std::vector<int> label = {0, 0, 1, -1, 2};
  for (double cell : {0.3, 2.0, 10.0}) {  // the answer must not depend on the grid
    const PointGrid grid(points, cell);
    c.set_clearance(2.0);
    c.set_max_foreign(2);
    EXPECT_TRUE(PassesClearance(c, grid, label, 0, {0.05, 0, 0})) << cell;  // 2 foreign: allowed
    c.set_max_foreign(1);
    EXPECT_FALSE(PassesClearance(c, grid, label, 0, {0.05, 0, 0})) << cell;
    c.set_clearance(1.0);
    EXPECT_TRUE(PassesClearance(c, grid, label, 0, {0.05, 0, 0})) << cell;  // none within 1 m
  }
}

TEST(ClearanceTest, ForeignReturnsThatSpreadMakeAFragmentHoweverFewTheyAre) {
  v1::GeometryConfig c;
  c.set_clearance(3.0);
  c.set_max_foreign(1 << 30);
  c.set_foreign_extent(1.0);
  // Cluster 0 at the origin. Another UAV 2 m away: two returns 0.4 m apart.
  std::vector<Eigen::Vector3f> points = {{0, 0, 0}, {2.0f, 0, 0}, {2.0f, 0.4f, 0}};
  std::vector<int> label = {0, 1, 1};
  // A surface's returns the same distance away span 0.9 m, then 1.2 m (the
  // diagonal of their box: sqrt(0.3^2 + 0.85^2) = 0.90, sqrt(0.3^2 + 1.16^2) = 1.20).
  const std::vector<Eigen::Vector3f> surface = {{-2.0f, 0, 0}, {-2.3f, 0.85f, 0}, {-2.3f, 1.16f, 0}};
  // Beyond the clearance: never counts, however far it spreads.
  const std::vector<Eigen::Vector3f> far = {{0, 0, 3.1f}, {0, 2.5f, 2.5f}};
  for (double cell : {0.3, 0.8, 10.0}) {  // the answer must not depend on the grid
    EXPECT_TRUE(PassesClearance(c, PointGrid(points, cell), label, 0, {0, 0, 0})) << cell;
    std::vector<Eigen::Vector3f> with_far = points;
    with_far.insert(with_far.end(), far.begin(), far.end());
    std::vector<int> far_label = label;
    far_label.insert(far_label.end(), {2, 2});
    EXPECT_TRUE(PassesClearance(c, PointGrid(with_far, cell), far_label, 0, {0, 0, 0})) << cell;
    std::vector<Eigen::Vector3f> with_surface = {points[0], surface[0], surface[1]};
    const std::vector<int> surface_label = {0, -1, 3};
    EXPECT_TRUE(PassesClearance(c, PointGrid(with_surface, cell), surface_label, 0, {0, 0, 0})) << cell;
    with_surface[2] = surface[2];
    EXPECT_FALSE(PassesClearance(c, PointGrid(with_surface, cell), surface_label, 0, {0, 0, 0})) << cell;
    c.set_foreign_extent(0.0);  // the rule off: only the count decides
    EXPECT_TRUE(PassesClearance(c, PointGrid(with_surface, cell), surface_label, 0, {0, 0, 0})) << cell;
    c.set_foreign_extent(1.0);
  }
}

TEST(ClearanceTest, ZeroClearanceOrDisabledLayerSkipsTheCheck) {
  v1::GeometryConfig c;
  c.set_max_foreign(0);
  const std::vector<Eigen::Vector3f> points = {{0, 0, 0}, {0.5f, 0, 0}};
  const std::vector<int> label = {0, 1};
  const PointGrid grid(points, 1.0);
  EXPECT_FALSE(PassesClearance(c, grid, label, 0, {0, 0, 0}));
  c.set_clearance(0.0);
  EXPECT_TRUE(PassesClearance(c, grid, label, 0, {0, 0, 0}));
  c.set_clearance(2.0);
  c.set_enabled(false);
  EXPECT_TRUE(PassesClearance(c, grid, label, 0, {0, 0, 0}));
}

}  // namespace
}  // namespace uavtrack::detect

#include "lib/detect/cluster_shape.h"

#include <vector>

#include "gtest/gtest.h"

namespace uavtrack::detect {
namespace {

TEST(ClusterShapeTest, OneOrTwoPointsUseTheMean) {
  const std::vector<Eigen::Vector3f> p = {{1, 2, 3}, {3, 2, 1}};
  const ClusterShape one = MeasureCluster(p, std::vector<int>{0});
  EXPECT_EQ(one.count, 1);
  EXPECT_EQ(one.centroid, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(one.extent, Eigen::Vector3d::Zero());
  const ClusterShape two = MeasureCluster(p, std::vector<int>{0, 1});
  EXPECT_EQ(two.centroid, Eigen::Vector3d(2, 2, 2));
  EXPECT_EQ(two.extent, Eigen::Vector3d(2, 0, 2));
}

TEST(ClusterShapeTest, RobustCentroidIsTheComponentWiseMedianFromThreePoints) {
  // An outlier (a rotor-blade hit) pulls the mean but not the median.
  const std::vector<Eigen::Vector3f> p = {{0, 0, 0}, {0.1f, 0.2f, 0}, {0.2f, 0.1f, 0}, {3, 3, 3}};
  const Eigen::Vector3d three = RobustCentroid(p, std::vector<int>{0, 1, 3});
  EXPECT_NEAR(three.x(), 0.1, 1e-7);
  EXPECT_NEAR(three.y(), 0.2, 1e-7);
  EXPECT_NEAR(three.z(), 0.0, 1e-7);
  // Even count: mean of the two middle values per axis.
  const Eigen::Vector3d four = RobustCentroid(p, std::vector<int>{0, 1, 2, 3});
  EXPECT_NEAR(four.x(), 0.15, 1e-7);
  EXPECT_NEAR(four.y(), 0.15, 1e-7);
  EXPECT_NEAR(four.z(), 0.0, 1e-7);
  // Two points: the mean.
  EXPECT_EQ(RobustCentroid(p, std::vector<int>{0, 3}), Eigen::Vector3d(1.5, 1.5, 1.5));
  // MeasureCluster reports the mean, the count and the extent.
  const ClusterShape shape = MeasureCluster(p, std::vector<int>{0, 1, 2, 3});
  EXPECT_EQ(shape.count, 4);
  EXPECT_NEAR(shape.extent.x(), 3.0, 1e-7);
  EXPECT_NEAR(shape.centroid.x(), 3.3 / 4, 1e-7);
}

TEST(ClusterShapeTest, OnlyTheListedPointsCount) {
  const std::vector<Eigen::Vector3f> p = {{100, 100, 100}, {1, 1, 1}, {2, 2, 2}};
  const ClusterShape s = MeasureCluster(p, std::vector<int>{1, 2});
  EXPECT_EQ(s.centroid, Eigen::Vector3d(1.5, 1.5, 1.5));
  EXPECT_EQ(s.extent, Eigen::Vector3d(1, 1, 1));
}

}  // namespace
}  // namespace uavtrack::detect

#include "lib/detect/voxel_downsample.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "gtest/gtest.h"

namespace uavtrack::detect {
namespace {

using Points = std::vector<Eigen::Vector3f>;

Points Sorted(Points p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return p;
}

void ExpectSameClouds(const Points& a, const Points& b) {
  ASSERT_EQ(a.size(), b.size());
  const Points sa = Sorted(a), sb = Sorted(b);
  for (size_t i = 0; i < sa.size(); ++i) {
    EXPECT_LT((sa[i] - sb[i]).norm(), 1e-5f) << "point " << i;
  }
}

Points UniformRandomCloud(uint32_t seed, int n, float extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  Points p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  return p;
}

TEST(VoxelDownsampleTest, ReplacesEachVoxelByTheCentroidOfItsPoints) {
  // Leaf 1: voxel [0,1)^3 holds three points, voxel [2,3)x[0,1)^2 one.
  const Points p = {{0.1f, 0.1f, 0.1f}, {0.5f, 0.2f, 0.3f}, {0.9f, 0.9f, 0.2f}, {2.5f, 0.5f, 0.5f}};
  auto out = VoxelDownsample(p, 1.0);
  ASSERT_TRUE(out.ok()) << out.status();
  ExpectSameClouds(*out, {{0.5f, 0.4f, 0.2f}, {2.5f, 0.5f, 0.5f}});
}

TEST(VoxelDownsampleTest, EqualsPclVoxelGridWhenPclCanIndexTheCloud) {
  const Points p = UniformRandomCloud(5, 5000, 3.0f);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& q : p) cloud->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(cloud);
  grid.setLeafSize(0.2f, 0.2f, 0.2f);
  pcl::PointCloud<pcl::PointXYZ> expected;
  grid.filter(expected);
  Points expected_points;
  for (const auto& q : expected) expected_points.emplace_back(q.x, q.y, q.z);

  auto out = VoxelDownsample(p, 0.2);
  ASSERT_TRUE(out.ok());
  ExpectSameClouds(*out, expected_points);
}

TEST(VoxelDownsampleTest, SplittingIntoBlocksGivesTheSameVoxels) {
  // Small blocks (4 voxels a side) cut the cloud into hundreds of pieces,
  // with negative coordinates on both sides of the origin.
  const Points p = UniformRandomCloud(9, 8000, 2.0f);
  auto whole = VoxelDownsample(p, 0.1);
  auto blocked = VoxelDownsampleInBlocks(p, 0.1, 4);
  ASSERT_TRUE(whole.ok() && blocked.ok());
  ExpectSameClouds(*whole, *blocked);
}

TEST(VoxelDownsampleTest, DownsamplesCloudsThatOverflowPclsIndex) {
  // 80 m across at a 4 cm leaf is 2000^3 voxels, beyond PCL's int32 index:
  // PCL alone returns this cloud unfiltered. Pairs of points 1 mm apart must
  // still merge into one voxel each.
  Points p;
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> cell(-990, 990);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3f c = 0.04f * Eigen::Vector3f(cell(rng), cell(rng), cell(rng)) +
                              Eigen::Vector3f(0.015f, 0.015f, 0.015f);
    p.push_back(c);
    p.push_back(c + Eigen::Vector3f(0.001f, 0.001f, 0.001f));
  }
  p.push_back({-40, -40, -40});
  p.push_back({40, 40, 40});

  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& q : p) cloud->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(cloud);
  grid.setLeafSize(0.04f, 0.04f, 0.04f);
  pcl::PointCloud<pcl::PointXYZ> pcl_out;
  grid.filter(pcl_out);
  EXPECT_EQ(pcl_out.size(), p.size()) << "PCL is expected to give up on this cloud";

  auto out = VoxelDownsample(p, 0.04);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->size(), 502u);  // 500 merged pairs + 2 corners (cells are distinct)
}

TEST(VoxelDownsampleTest, RefusesANonPositiveOrNonFiniteLeaf) {
  const Points p = {{0, 0, 0}};
  for (double leaf : {0.0, -0.05, std::nan(""), double{INFINITY}}) {
    auto out = VoxelDownsample(p, leaf);
    EXPECT_EQ(out.status().code(), absl::StatusCode::kInvalidArgument) << leaf;
    EXPECT_NE(out.status().message().find("leaf"), std::string::npos);
  }
}

TEST(VoxelDownsampleTest, EmptyInputGivesEmptyOutput) {
  auto out = VoxelDownsample({}, 0.05);
  ASSERT_TRUE(out.ok());
  EXPECT_TRUE(out->empty());
}

}  // namespace
}  // namespace uavtrack::detect

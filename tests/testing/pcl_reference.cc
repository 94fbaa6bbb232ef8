#include "tests/testing/pcl_reference.h"

#include <algorithm>
#include <limits>
#include <memory>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

namespace uavtrack::testing_util {

std::vector<pcl::PointIndices> RunPclEuclideanClusterExtraction(
    absl::Span<const Eigen::Vector3f> points, float tolerance) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const Eigen::Vector3f& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ece;
  ece.setClusterTolerance(tolerance);
  ece.setMinClusterSize(1);
  ece.setMaxClusterSize(std::numeric_limits<int>::max());
  ece.setSearchMethod(tree);
  ece.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ece.extract(clusters);
  return clusters;
}

Partition PartitionOf(const std::vector<pcl::PointIndices>& clusters) {
  Partition out;
  for (const pcl::PointIndices& c : clusters) {
    std::vector<int> indices(c.indices.begin(), c.indices.end());
    std::sort(indices.begin(), indices.end());
    out.insert(std::move(indices));
  }
  return out;
}

Partition PclEuclideanClusters(absl::Span<const Eigen::Vector3f> points, float tolerance) {
  return PartitionOf(RunPclEuclideanClusterExtraction(points, tolerance));
}

Partition PartitionOf(const detect::Clustering& clustering) {
  Partition out;
  for (int c = 0; c < clustering.num_clusters(); ++c) {
    out.emplace(clustering.cluster(c).begin(), clustering.cluster(c).end());
  }
  return out;
}

}  // namespace uavtrack::testing_util

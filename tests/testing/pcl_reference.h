// PCL's EuclideanClusterExtraction as the reference that DBSCAN with
// min_pts = 1 must equal, shared by the tests and the benchmark.
#ifndef UAVTRACK_TESTS_TESTING_PCL_REFERENCE_H_
#define UAVTRACK_TESTS_TESTING_PCL_REFERENCE_H_

#include <set>
#include <vector>

#include <Eigen/Core>
#include <pcl/PointIndices.h>

#include "absl/types/span.h"
#include "lib/detect/dbscan.h"

namespace uavtrack::testing_util {

// A partition as a set of sorted index lists, whatever the numbering.
using Partition = std::set<std::vector<int>>;

// PCL's EuclideanClusterExtraction on `points` with `tolerance` (its
// kd-tree built here, clusters of any size), as PCL returns them: what the
// benchmark times.
std::vector<pcl::PointIndices> RunPclEuclideanClusterExtraction(
    absl::Span<const Eigen::Vector3f> points, float tolerance);

Partition PartitionOf(const std::vector<pcl::PointIndices>& clusters);

// RunPclEuclideanClusterExtraction as a partition.
Partition PclEuclideanClusters(absl::Span<const Eigen::Vector3f> points, float tolerance);

Partition PartitionOf(const detect::Clustering& clustering);

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_PCL_REFERENCE_H_

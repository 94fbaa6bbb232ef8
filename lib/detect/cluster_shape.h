// What the validation layers and the tracker need to know about a cluster:
// its size, its extent and its centroid (Sec. III-B2).
#ifndef UAVTRACK_DETECT_CLUSTER_SHAPE_H_
#define UAVTRACK_DETECT_CLUSTER_SHAPE_H_

#include <Eigen/Core>

#include "absl/types/span.h"

namespace uavtrack::detect {

struct ClusterShape {
  int count = 0;
  // Axis-aligned extent e_d = max - min along each axis, sensor frame.
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
  // The arithmetic mean from MeasureCluster; RobustCentroid's value once the
  // cluster is worth it.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

// Count, extent and mean of points[indices], in one pass; `indices` must
// not be empty.
ClusterShape MeasureCluster(absl::Span<const Eigen::Vector3f> points,
                            absl::Span<const int> indices);

// The paper's centroid: component-wise median for 3 or more points (robust
// to a rotor-blade or specular outlier), arithmetic mean for 1 or 2 (where
// the median is the mean anyway); an even count takes the mean of the two
// middle values. Kept apart from MeasureCluster because it costs a sort per
// axis, wasted on the walls that Layer 1 rejects by size.
Eigen::Vector3d RobustCentroid(absl::Span<const Eigen::Vector3f> points,
                               absl::Span<const int> indices);

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_CLUSTER_SHAPE_H_

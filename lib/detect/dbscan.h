// Stage 3 of the detector: density-based clustering (DBSCAN, Ester et al.
// 1996) with the paper's range-adaptive radius (eq. 2).
//
// Semantics, fixed so that tests can pin them down:
// - Two points are neighbours when their distance is strictly less than eps
//   (the squared distance and eps^2 compared in float, as PCL's kd-tree radius
//   search does). With a per-point radius, the pair's eps is the larger of
//   the two points' radii, which keeps the relation symmetric.
// - A point is a core point when it has at least min_pts neighbours, itself
//   included.
// - Core points that are neighbours belong to the same cluster (transitively).
// - A border point (not core, but a neighbour of a core point) joins the
//   cluster of its nearest core neighbour, the lower index on a tie, so the
//   result does not depend on the order of the input.
// - Every other point is noise and belongs to no cluster.
// With min_pts = 1 every point is core and the clusters are the connected
// components of the neighbour graph: exactly PCL's EuclideanClusterExtraction
// with the same tolerance (tests/detect/dbscan_test.cc shows it).
//
// The neighbour search is a uniform grid of cells of side eps, sorted by cell,
// so that the cost is linear in the number of neighbour pairs visited.
#ifndef UAVTRACK_DETECT_DBSCAN_H_
#define UAVTRACK_DETECT_DBSCAN_H_

#include <vector>

#include <Eigen/Core>

#include "absl/types/span.h"
#include "uavtrack/v1/detector_config.pb.h"

namespace uavtrack::detect {

inline constexpr int kNoise = -1;

// Clusters numbered 0..num_clusters()-1 in the order of their lowest point
// index; the members of each cluster ascending.
struct Clustering {
  std::vector<int> label;   // per input point: its cluster, or kNoise
  std::vector<int> member;  // point indices grouped by cluster
  std::vector<int> offset;  // cluster c is member[offset[c], offset[c+1])

  int num_clusters() const { return static_cast<int>(offset.size()) - 1; }
  absl::Span<const int> cluster(int c) const {
    return absl::MakeConstSpan(member).subspan(offset[c], offset[c + 1] - offset[c]);
  }
};

// eq. 2: eps(r) = eps0 + alpha * max(r - r_ref, 0).
double AdaptiveEps(const v1::ClusteringConfig& config, double range);

// DBSCAN with one radius for all points. eps > 0, min_pts >= 1; points finite.
Clustering Dbscan(absl::Span<const Eigen::Vector3f> points, float eps, int min_pts);

// DBSCAN with a radius per point (eps.size() == points.size(), all > 0).
Clustering DbscanPerPointEps(absl::Span<const Eigen::Vector3f> points,
                             absl::Span<const float> eps, int min_pts);

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_DBSCAN_H_

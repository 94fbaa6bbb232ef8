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
//   cluster of its nearest core neighbour, the lower input index on a tie:
//   the result is deterministic, and but for such exact ties the partition
//   does not depend on the order of the input.
// - Every other point is noise and belongs to no cluster.
// - eps <= 0 or NaN has no neighbours at all: every point is noise.
// With min_pts = 1 every point is core and the clusters are the connected
// components of the neighbour graph: exactly PCL's EuclideanClusterExtraction
// with the same tolerance (tests/detect/dbscan_test.cc shows it).
// The neighbour search is a PointGrid with cells of side eps, so a run costs
// about linear time in the points on the dense surfaces of a LiDAR scan.
#ifndef UAVTRACK_DETECT_DBSCAN_H_
#define UAVTRACK_DETECT_DBSCAN_H_

#include <vector>

#include <Eigen/Core>

#include "absl/types/span.h"
#include "lib/detect/point_grid.h"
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

// Runs DBSCAN again and again on new clouds, keeping its working memory:
// once warm it allocates nothing per scan (fresh megabytes per scan cost
// more in page faults than the clustering itself). Not thread-safe.
class DbscanClusterer {
 public:
  // One radius for all points; min_pts >= 1; points finite. The result
  // stays valid until the next call.
  const Clustering& Run(absl::Span<const Eigen::Vector3f> points, float eps, int min_pts);

  // A radius per point. eps.size() must equal points.size(); when it does
  // not, every point is noise.
  const Clustering& RunPerPointEps(absl::Span<const Eigen::Vector3f> points,
                                   absl::Span<const float> eps, int min_pts);

  // The index the last run built over its points (cells of side ~eps), for
  // further neighbourhood queries on the same points; empty before a run and
  // after a run that had no points or no positive eps.
  const PointGrid& grid() const { return grid_; }

 private:
  template <typename Radius>
  void Cluster(absl::Span<const Eigen::Vector3f> points, double max_eps, int min_pts, Radius radius);
  void NumberClusters();

  Clustering result_;
  PointGrid grid_;
  std::vector<float> r2_, sorted_r2_;
  std::vector<char> core_, whole_;
  std::vector<int> first_core_, parent_, anchor_, sorted_position_, cluster_of_root_, size_, fill_;
};

// One-off DBSCAN with one radius (a fresh DbscanClusterer).
Clustering Dbscan(absl::Span<const Eigen::Vector3f> points, float eps, int min_pts);

// One-off DBSCAN with a radius per point.
Clustering DbscanPerPointEps(absl::Span<const Eigen::Vector3f> points,
                             absl::Span<const float> eps, int min_pts);

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_DBSCAN_H_

#include "lib/detect/cluster_shape.h"

#include <algorithm>
#include <vector>

namespace uavtrack::detect {
namespace {

constexpr int kMedianMinPoints = 3;  // paper: median when n_c >= 3

double Median(std::vector<double>* values) {
  const size_t n = values->size();
  const auto mid = values->begin() + n / 2;
  std::nth_element(values->begin(), mid, values->end());
  if (n % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(values->begin(), mid);
  return 0.5 * (lower + upper);
}

}  // namespace

ClusterShape MeasureCluster(absl::Span<const Eigen::Vector3f> points,
                            absl::Span<const int> indices) {
  ClusterShape shape;
  shape.count = static_cast<int>(indices.size());
  Eigen::Vector3d lo = points[indices[0]].cast<double>(), hi = lo;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d p = points[i].cast<double>();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    sum += p;
  }
  shape.extent = hi - lo;
  shape.centroid = sum / shape.count;
  return shape;
}

Eigen::Vector3d RobustCentroid(absl::Span<const Eigen::Vector3f> points,
                               absl::Span<const int> indices) {
  if (static_cast<int>(indices.size()) < kMedianMinPoints) {
    return MeasureCluster(points, indices).centroid;
  }
  Eigen::Vector3d centroid;
  std::vector<double> axis(indices.size());
  for (int a = 0; a < 3; ++a) {
    for (size_t k = 0; k < indices.size(); ++k) axis[k] = points[indices[k]][a];
    centroid[a] = Median(&axis);
  }
  return centroid;
}

}  // namespace uavtrack::detect

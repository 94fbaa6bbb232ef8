#include "lib/detect/roi_filter.h"

#include <cmath>

namespace uavtrack::detect {

RoiResult ApplyRoiFilter(const v1::RoiConfig& config,
                         absl::Span<const LidarPoint> points,
                         const Eigen::Quaterniond& sensor_to_global) {
  RoiResult result;
  result.points.reserve(points.size());
  result.source.reserve(points.size());
  // Only the global z of each point is needed: the last row of R_GL.
  const Eigen::RowVector3d up_row =
      sensor_to_global.normalized().toRotationMatrix().row(2);
  const double r_max_sq = config.r_max() * config.r_max();
  const double h_min = config.h_min();

  double range_sum = 0.0;
  int64_t valid_returns = 0;
  RoiCounts& counts = result.counts;
  for (size_t i = 0; i < points.size(); ++i) {
    const LidarPoint& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++counts.non_finite;
      continue;
    }
    const Eigen::Vector3d q(p.x, p.y, p.z);
    const double range_sq = q.squaredNorm();
    if (range_sq == 0.0) {
      ++counts.no_return;
      continue;
    }
    range_sum += std::sqrt(range_sq);
    ++valid_returns;
    if (range_sq > r_max_sq) {
      ++counts.beyond_range;
      continue;
    }
    if (InSelfExclusion(config, q)) {
      ++counts.self_return;
      continue;
    }
    if (up_row.dot(q) < h_min) {
      ++counts.below_floor;
      continue;
    }
    ++counts.kept;
    result.points.emplace_back(p.x, p.y, p.z);
    result.source.push_back(static_cast<uint32_t>(i));
  }
  result.mean_range = valid_returns > 0 ? range_sum / valid_returns : 0.0;
  return result;
}

}  // namespace uavtrack::detect

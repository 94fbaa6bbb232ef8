#include "lib/detect/geometry_validator.h"

#include <Eigen/Geometry>

namespace uavtrack::detect {

bool PassesGeometry(const v1::GeometryConfig& config, const ClusterShape& shape) {
  if (!config.enabled()) return true;
  return shape.count >= config.n_min() && shape.count <= config.n_max() &&
         shape.extent.maxCoeff() < config.e_max();
}

bool PassesClearance(const v1::GeometryConfig& config, const PointGrid& grid,
                     absl::Span<const int> label, int cluster, const Eigen::Vector3d& centroid) {
  if (!config.enabled() || config.clearance() <= 0.0) return true;
  const Eigen::Vector3f c = centroid.cast<float>();
  const float r2 = static_cast<float>(config.clearance() * config.clearance());
  const bool by_extent = config.foreign_extent() > 0.0;
  const float extent2 = static_cast<float>(config.foreign_extent() * config.foreign_extent());
  int foreign = 0;
  Eigen::AlignedBox3f span;
  bool fragment = false;
  grid.VisitNear(c, config.clearance(), [&](int s) {
    if (label[grid.original(s)] == cluster) return true;
    const Eigen::Vector3f p(grid.x(s), grid.y(s), grid.z(s));
    if ((p - c).squaredNorm() >= r2) return true;
    span.extend(p);
    fragment = ++foreign > config.max_foreign() || (by_extent && span.diagonal().squaredNorm() >= extent2);
    return !fragment;
  });
  return !fragment;
}

}  // namespace uavtrack::detect

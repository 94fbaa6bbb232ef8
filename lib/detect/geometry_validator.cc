#include "lib/detect/geometry_validator.h"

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
  int foreign = 0;
  grid.VisitNear(c, config.clearance(), [&](int s) {
    if (label[grid.original(s)] == cluster) return true;
    if ((Eigen::Vector3f(grid.x(s), grid.y(s), grid.z(s)) - c).squaredNorm() >= r2) return true;
    return ++foreign <= config.max_foreign();
  });
  return foreign <= config.max_foreign();
}

}  // namespace uavtrack::detect

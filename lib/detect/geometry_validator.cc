#include "lib/detect/geometry_validator.h"

namespace uavtrack::detect {

bool PassesGeometry(const v1::GeometryConfig& config, const ClusterShape& shape) {
  if (!config.enabled()) return true;
  return shape.count >= config.n_min() && shape.count <= config.n_max() &&
         shape.extent.maxCoeff() < config.e_max();
}

}  // namespace uavtrack::detect

// Layer 1 of the validation (Sec. III-B2): a cluster can only be a small UAV
// if it has n_min..n_max points and no axis-aligned extent of e_max or more.
#ifndef UAVTRACK_DETECT_GEOMETRY_VALIDATOR_H_
#define UAVTRACK_DETECT_GEOMETRY_VALIDATOR_H_

#include "lib/detect/cluster_shape.h"
#include "uavtrack/v1/detector_config.pb.h"

namespace uavtrack::detect {

// True when the layer is disabled or the shape satisfies
// n_min <= count <= n_max and max(e_x, e_y, e_z) < e_max.
bool PassesGeometry(const v1::GeometryConfig& config, const ClusterShape& shape);

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_GEOMETRY_VALIDATOR_H_

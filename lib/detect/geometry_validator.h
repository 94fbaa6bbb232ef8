// Layer 1 of the validation (Sec. III-B2): a cluster can only be a small UAV
// if it has n_min..n_max points and no axis-aligned extent of e_max or more,
// and (our addition, see GeometryConfig.clearance) if it stands in free air.
#ifndef UAVTRACK_DETECT_GEOMETRY_VALIDATOR_H_
#define UAVTRACK_DETECT_GEOMETRY_VALIDATOR_H_

#include <Eigen/Core>

#include "absl/types/span.h"
#include "lib/detect/cluster_shape.h"
#include "lib/detect/point_grid.h"
#include "uavtrack/v1/detector_config.pb.h"

namespace uavtrack::detect {

// True when the layer is disabled or the shape satisfies
// n_min <= count <= n_max and max(e_x, e_y, e_z) < e_max.
bool PassesGeometry(const v1::GeometryConfig& config, const ClusterShape& shape);

// True when the layer or the clearance check is disabled, or the points of
// `grid` that are not in cluster `cluster` (per `label`, indexed like the
// grid's input) and lie within `clearance` of `centroid` are at most
// max_foreign and, when foreign_extent > 0, span less than foreign_extent
// (their bounding box's diagonal). Stops at the first point that breaks
// either. Any grid over the points answers (the detector reuses the
// clustering's).
bool PassesClearance(const v1::GeometryConfig& config, const PointGrid& grid,
                     absl::Span<const int> label, int cluster, const Eigen::Vector3d& centroid);

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_GEOMETRY_VALIDATOR_H_

// Checks the numbers a shape is made of before the ray intersections of
// shapes.h rely on them: those assume positive sizes and unit rotations and
// axes.
#ifndef UAVTRACK_SIM_SHAPE_VALIDATION_H_
#define UAVTRACK_SIM_SHAPE_VALIDATION_H_

#include "absl/status/statusor.h"
#include "lib/sim/shapes.h"

namespace uavtrack::sim {

// The shape with its rotation (box) or axis (cylinder) normalised, when every
// number is finite, sizes are positive, reflectivity is in [0, 1] and
// rotations and axes have unit length within kQuaternionNormTolerance
// (core/pose.h). The tolerance admits values written with a few decimals;
// normalising them keeps the intersections exact. Otherwise InvalidArgument
// naming the field, e.g. "box half_extents[1] = 0: must be > 0".
absl::StatusOr<Shape> ValidateShape(const Shape& shape);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SHAPE_VALIDATION_H_

// Range checks for configuration fields. Each failure is InvalidArgument with
// the field's path and value, e.g. "clustering.voxel_size = -0.1: must be > 0",
// so that a user can find the line to fix.
#ifndef UAVTRACK_CONFIG_FIELD_CHECKS_H_
#define UAVTRACK_CONFIG_FIELD_CHECKS_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace uavtrack::config {

// Finite and > lower (strictly) or >= lower (inclusive).
absl::Status CheckAbove(absl::string_view field, double value, double lower,
                        bool inclusive);
// Finite and in [lower, upper].
absl::Status CheckInRange(absl::string_view field, double value, double lower,
                          double upper);
absl::Status CheckIntInRange(absl::string_view field, int64_t value,
                             int64_t lower, int64_t upper);

}  // namespace uavtrack::config

#endif  // UAVTRACK_CONFIG_FIELD_CHECKS_H_

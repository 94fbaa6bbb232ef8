#include "lib/config/field_checks.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace uavtrack::config {
namespace {

absl::Status Bad(absl::string_view field, double value, absl::string_view rule) {
  return absl::InvalidArgumentError(absl::StrCat(field, " = ", value, ": ", rule));
}

}  // namespace

absl::Status CheckAbove(absl::string_view field, double value, double lower,
                        bool inclusive) {
  if (!std::isfinite(value)) return Bad(field, value, "must be finite");
  if (inclusive ? value < lower : value <= lower) {
    return Bad(field, value, absl::StrCat("must be ", inclusive ? ">= " : "> ", lower));
  }
  return absl::OkStatus();
}

absl::Status CheckInRange(absl::string_view field, double value, double lower,
                          double upper) {
  if (!std::isfinite(value)) return Bad(field, value, "must be finite");
  if (value < lower || value > upper) {
    return Bad(field, value, absl::StrCat("must be in [", lower, ", ", upper, "]"));
  }
  return absl::OkStatus();
}

absl::Status CheckIntInRange(absl::string_view field, int64_t value,
                             int64_t lower, int64_t upper) {
  if (value < lower || value > upper) {
    return absl::InvalidArgumentError(absl::StrCat(
        field, " = ", value, ": must be in [", lower, ", ", upper, "]"));
  }
  return absl::OkStatus();
}

}  // namespace uavtrack::config

#include "lib/sim/shape_validation.h"

#include <limits>
#include <variant>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "lib/config/field_checks.h"
#include "lib/core/pose.h"
#include "lib/core/status_macros.h"

namespace uavtrack::sim {
namespace {

using config::CheckAbove;
using config::CheckInRange;

// Any finite value: CheckInRange's bounds, for its "must be finite".
constexpr double kLowest = std::numeric_limits<double>::lowest();
constexpr double kMax = std::numeric_limits<double>::max();

absl::Status CheckFinite(absl::string_view field, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    UAVTRACK_RETURN_IF_ERROR(
        CheckInRange(absl::StrCat(field, "[", i, "]"), v[i], kLowest, kMax));
  }
  return absl::OkStatus();
}

absl::Status CheckPositive(absl::string_view field, double value) {
  return CheckAbove(field, value, 0.0, /*inclusive=*/false);
}

absl::Status CheckReflectivity(absl::string_view shape, double reflectivity) {
  return CheckInRange(absl::StrCat(shape, " reflectivity"), reflectivity, 0.0,
                      1.0);
}

absl::Status CheckUnitNorm(absl::string_view field, double norm) {
  return CheckInRange(absl::StrCat(field, " norm"), norm,
                      1.0 - kQuaternionNormTolerance,
                      1.0 + kQuaternionNormTolerance);
}

absl::StatusOr<Shape> Validate(const HorizontalPlane& plane) {
  UAVTRACK_RETURN_IF_ERROR(
      CheckInRange("plane height", plane.height, kLowest, kMax));
  UAVTRACK_RETURN_IF_ERROR(CheckReflectivity("plane", plane.reflectivity));
  return plane;
}

absl::StatusOr<Shape> Validate(const Box& box) {
  UAVTRACK_RETURN_IF_ERROR(CheckFinite("box center", box.center));
  for (int i = 0; i < 3; ++i) {
    UAVTRACK_RETURN_IF_ERROR(CheckPositive(
        absl::StrCat("box half_extents[", i, "]"), box.half_extents[i]));
  }
  UAVTRACK_RETURN_IF_ERROR(
      CheckUnitNorm("box rotation", box.rotation.coeffs().norm()));
  UAVTRACK_RETURN_IF_ERROR(CheckReflectivity("box", box.reflectivity));
  Box out = box;
  out.rotation.normalize();
  return out;
}

absl::StatusOr<Shape> Validate(const Cylinder& cylinder) {
  UAVTRACK_RETURN_IF_ERROR(CheckFinite("cylinder center", cylinder.center));
  UAVTRACK_RETURN_IF_ERROR(
      CheckUnitNorm("cylinder axis", cylinder.axis.norm()));
  UAVTRACK_RETURN_IF_ERROR(CheckPositive("cylinder radius", cylinder.radius));
  UAVTRACK_RETURN_IF_ERROR(
      CheckPositive("cylinder half_length", cylinder.half_length));
  UAVTRACK_RETURN_IF_ERROR(
      CheckReflectivity("cylinder", cylinder.reflectivity));
  Cylinder out = cylinder;
  out.axis.normalize();
  return out;
}

absl::StatusOr<Shape> Validate(const Sphere& sphere) {
  UAVTRACK_RETURN_IF_ERROR(CheckFinite("sphere center", sphere.center));
  UAVTRACK_RETURN_IF_ERROR(CheckPositive("sphere radius", sphere.radius));
  UAVTRACK_RETURN_IF_ERROR(CheckReflectivity("sphere", sphere.reflectivity));
  return sphere;
}

// The clumps were checked when they were made (LeafClumps::Create).
absl::StatusOr<Shape> Validate(const Foliage& foliage) {
  if (!foliage.clumps) return absl::InvalidArgumentError("foliage has no clumps");
  UAVTRACK_RETURN_IF_ERROR(CheckReflectivity("foliage", foliage.reflectivity));
  return foliage;
}

}  // namespace

absl::StatusOr<Shape> ValidateShape(const Shape& shape) {
  return std::visit([](const auto& s) { return Validate(s); }, shape);
}

}  // namespace uavtrack::sim

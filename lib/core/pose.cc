#include "lib/core/pose.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace uavtrack {

absl::Status CheckPose(const Pose& pose) {
  if (!pose.position.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "pose position is not finite: (", pose.position.x(), ", ",
        pose.position.y(), ", ", pose.position.z(), ")"));
  }
  const Eigen::Vector4d q = pose.orientation.coeffs();
  if (!q.allFinite()) {
    return absl::InvalidArgumentError("pose quaternion is not finite");
  }
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    return absl::InvalidArgumentError(
        absl::StrCat("pose quaternion is not unit: norm ", norm,
                     " (tolerance ", kQuaternionNormTolerance, ")"));
  }
  return absl::OkStatus();
}

absl::StatusOr<Pose> ValidatePose(const Pose& pose) {
  if (absl::Status checked = CheckPose(pose); !checked.ok()) return checked;
  Pose out = pose;
  out.orientation.normalize();
  return out;
}

Pose InterpolatePose(const Pose& a, const Pose& b, double w) {
  Pose out;
  out.position = (1.0 - w) * a.position + w * b.position;
  out.orientation = a.orientation.slerp(w, b.orientation);
  return out;
}

Pose ComposePoses(const Pose& b_in_a, const Pose& c_in_b) {
  Pose c_in_a;
  c_in_a.position = b_in_a.ToGlobal(c_in_b.position);
  c_in_a.orientation = b_in_a.orientation * c_in_b.orientation;
  return c_in_a;
}

}  // namespace uavtrack

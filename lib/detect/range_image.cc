#include "lib/detect/range_image.h"

#include <algorithm>
#include <cmath>

namespace uavtrack::detect {

int RangeImage::BinOf(const Eigen::Vector3f& d) {
  const Eigen::Vector3f a = d.cwiseAbs();
  // The face is the axis of the largest component and its sign; (u, v) the
  // other two components over it, in [-1, 1].
  int axis = 0;
  if (a.y() > a[axis]) axis = 1;
  if (a.z() > a[axis]) axis = 2;
  const int face = 2 * axis + (d[axis] < 0.0f ? 1 : 0);
  const float inverse = 1.0f / a[axis];
  const float u = d[(axis + 1) % 3] * inverse;
  const float v = d[(axis + 2) % 3] * inverse;
  const auto cell = [](float w) {
    const int i = static_cast<int>((w + 1.0f) * (0.5f * kFaceBins));
    return std::clamp(i, 0, kFaceBins - 1);
  };
  return (face * kFaceBins + cell(u)) * kFaceBins + cell(v);
}

void RangeImage::Build(absl::Span<const Eigen::Vector3f> points, const Pose& pose) {
  std::fill(nearest_.begin(), nearest_.end(), 0.0f);
  origin_ = pose.position;
  returns_ = static_cast<int64_t>(points.size());
  const Eigen::Matrix3f rotation = pose.orientation.toRotationMatrix().cast<float>();
  for (const Eigen::Vector3f& p : points) {
    const float range = p.norm();
    float& nearest = nearest_[BinOf(rotation * p)];
    // A select, not a branch: which return of a bin comes first is random.
    nearest = nearest == 0.0f || range < nearest ? range : nearest;
  }
}

float RangeImage::NearestReturn(const Eigen::Vector3d& p_global) const {
  const Eigen::Vector3d d = p_global - origin_;
  if (d.isZero()) return 0.0f;
  return nearest_[BinOf(d.cast<float>())];
}

RayEvidence RangeImage::Classify(const Eigen::Vector3d& p_global, double margin) const {
  const double range = (p_global - origin_).norm();
  const float nearest = NearestReturn(p_global);
  if (nearest == 0.0f) return RayEvidence::kNoReturn;
  if (nearest > range + margin) return RayEvidence::kSeenThrough;
  if (nearest < range - margin) return RayEvidence::kOccluded;
  return RayEvidence::kHit;
}

}  // namespace uavtrack::detect

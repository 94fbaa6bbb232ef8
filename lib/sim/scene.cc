#include "lib/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/sim/shape_validation.h"

namespace uavtrack::sim {

absl::StatusOr<Scene> Scene::Create(std::vector<Shape> static_shapes,
                                    std::vector<Target> targets) {
  std::vector<std::optional<BoundingSphere>> static_bounds;
  static_bounds.reserve(static_shapes.size());
  for (size_t i = 0; i < static_shapes.size(); ++i) {
    absl::StatusOr<Shape> valid = ValidateShape(static_shapes[i]);
    if (!valid.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("static shape ", i, ": ", valid.status().message()));
    }
    static_shapes[i] = *std::move(valid);
    static_bounds.push_back(BoundsOf(static_shapes[i]));
  }

  std::vector<PlacedTarget> placed;
  placed.reserve(targets.size());
  absl::flat_hash_set<int64_t> ids;
  for (size_t i = 0; i < targets.size(); ++i) {
    Target& target = targets[i];
    const std::string name =
        absl::StrCat("target ", i, " (id ", target.id, ")");
    if (!ids.insert(target.id).second) {
      return absl::InvalidArgumentError(absl::StrCat(name, ": repeated id"));
    }
    if (!target.position.allFinite() || !std::isfinite(target.yaw_rad)) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": position and yaw must be finite"));
    }
    // The target's bounding sphere is centred on the body and reaches the
    // farthest part.
    double radius = 0.0;
    for (size_t p = 0; p < target.model.parts.size(); ++p) {
      Shape& part = target.model.parts[p];
      absl::StatusOr<Shape> valid = ValidateShape(part);
      if (!valid.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat(name, " part ", p, ": ", valid.status().message()));
      }
      part = *std::move(valid);
      const std::optional<BoundingSphere> bounds = BoundsOf(part);
      if (!bounds) {
        return absl::InvalidArgumentError(
            absl::StrCat(name, " part ", p, ": a target part must be bounded"));
      }
      radius = std::max(radius, bounds->center.norm() + bounds->radius);
    }
    const Eigen::Quaterniond body_to_world(
        Eigen::AngleAxisd(target.yaw_rad, Eigen::Vector3d::UnitZ()));
    placed.push_back(
        {BoundingSphere{target.position, radius}, body_to_world.conjugate()});
  }
  return Scene(std::move(static_shapes), std::move(static_bounds),
               std::move(targets), std::move(placed));
}

std::optional<RayHit> Scene::RayCast(
    const Ray& ray, double min_range, double max_range,
    std::optional<int64_t> ignored_target) const {
  // `nearest` shrinks as hits are found, so every later test is limited to
  // what could still be closer.
  std::optional<RayHit> hit;
  double nearest = max_range;
  for (size_t i = 0; i < static_shapes_.size(); ++i) {
    const std::optional<BoundingSphere>& bounds = static_bounds_[i];
    if (bounds && !MayIntersect(ray, *bounds, min_range, nearest)) continue;
    const std::optional<double> t =
        Intersect(ray, static_shapes_[i], min_range, nearest);
    if (!t) continue;
    nearest = *t;
    hit = RayHit{*t, Reflectivity(static_shapes_[i]), HitKind::kStatic,
                 static_cast<int>(i)};
  }
  for (size_t i = 0; i < targets_.size(); ++i) {
    const Target& target = targets_[i];
    if (ignored_target && target.id == *ignored_target) continue;
    const PlacedTarget& placed = placed_[i];
    if (!MayIntersect(ray, placed.bounds, min_range, nearest)) continue;
    // The parts live in the body frame: move the ray there instead.
    const Ray in_body{placed.world_to_body * (ray.origin - target.position),
                      placed.world_to_body * ray.direction};
    for (const Shape& part : target.model.parts) {
      const std::optional<double> t =
          Intersect(in_body, part, min_range, nearest);
      if (!t) continue;
      nearest = *t;
      hit =
          RayHit{*t, Reflectivity(part), HitKind::kTarget, static_cast<int>(i)};
    }
  }
  return hit;
}

}  // namespace uavtrack::sim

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

// Inline: the two loops below call these once per object and ray.
inline void Scene::CastAtStatic(size_t i, const Ray& ray, double min_range,
                                double& nearest,
                                std::optional<RayHit>& hit) const {
  const std::optional<BoundingSphere>& bounds = static_bounds_[i];
  if (bounds && !MayIntersect(ray, *bounds, min_range, nearest)) return;
  const std::optional<double> t =
      Intersect(ray, static_shapes_[i], min_range, nearest);
  if (!t) return;
  nearest = *t;
  hit = RayHit{*t, Reflectivity(static_shapes_[i]), HitKind::kStatic,
               static_cast<int>(i)};
}

inline void Scene::CastAtTarget(size_t i, const Ray& ray, double min_range,
                                double& nearest,
                                std::optional<RayHit>& hit) const {
  const Target& target = targets_[i];
  const PlacedTarget& placed = placed_[i];
  if (!MayIntersect(ray, placed.bounds, min_range, nearest)) return;
  // The parts live in the body frame: move the ray there instead.
  const Ray in_body{placed.world_to_body * (ray.origin - target.position),
                    placed.world_to_body * ray.direction};
  for (const Shape& part : target.model.parts) {
    const std::optional<double> t =
        Intersect(in_body, part, min_range, nearest);
    if (!t) continue;
    nearest = *t;
    hit = RayHit{*t, Reflectivity(part), HitKind::kTarget, static_cast<int>(i)};
  }
}

std::optional<RayHit> Scene::RayCast(
    const Ray& ray, double min_range, double max_range,
    std::optional<int64_t> ignored_target) const {
  // `nearest` shrinks as hits are found, so every later test is limited to
  // what could still be closer.
  std::optional<RayHit> hit;
  double nearest = max_range;
  for (size_t i = 0; i < static_shapes_.size(); ++i) {
    CastAtStatic(i, ray, min_range, nearest, hit);
  }
  for (size_t i = 0; i < targets_.size(); ++i) {
    if (ignored_target && targets_[i].id == *ignored_target) continue;
    CastAtTarget(i, ray, min_range, nearest, hit);
  }
  return hit;
}

namespace {

// A cheap stand-in for the azimuth atan2(y, x) of a direction (x, y) != 0:
// in [0, 4), growing with the azimuth from 0 at +x through 1 at +y, 2 at -x
// and 3 at -y (one division instead of an atan2). It only has to be
// monotonic: the sector bounds of an object are computed with it too.
double PseudoAzimuth(double x, double y) {
  if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

// A sector's index from a PseudoAzimuth (which rounding can carry to 4).
int SectorOf(double pseudo_azimuth, int sectors) {
  const int b = static_cast<int>(pseudo_azimuth * (sectors / 4.0));
  return std::clamp(b, 0, sectors - 1);
}

// Widens every angle below, in radians, far beyond the rounding errors of
// the trigonometry (about 1e-15), so that no ray is put in the wrong sector
// by rounding; it costs nothing measurable in sectors.
constexpr double kAngleMargin = 1e-6;

// The sectors, first and last (inclusive, counter-clockwise, wrapping past
// kBins - 1 to 0), of the directions from `origin` that can meet `sphere`;
// nothing when they can point anywhere in azimuth (the origin inside or on
// the sphere, or the sphere's cone of directions around the vertical).
std::optional<std::pair<int, int>> SectorsOf(const BoundingSphere& sphere,
                                             const Eigen::Vector3d& origin,
                                             int sectors) {
  const Eigen::Vector3d to_center = sphere.center - origin;
  const double distance = to_center.norm();
  const double horizontal = std::hypot(to_center.x(), to_center.y());
  if (!(sphere.radius < distance * (1.0 - 1e-9)) || horizontal == 0.0) {
    return std::nullopt;
  }
  // Every direction that meets the sphere lies within `cone` of the
  // centre's direction, which stands at `elevation` above the horizontal.
  // That cap of the unit sphere spans an azimuth of +-asin(sin(cone) /
  // cos(elevation)) around the centre's, unless it reaches a pole.
  const double cone = std::asin(sphere.radius / distance) + kAngleMargin;
  const double elevation =
      std::abs(std::atan2(to_center.z(), horizontal)) + kAngleMargin;
  if (cone + elevation >= M_PI / 2) return std::nullopt;
  const double sine = std::sin(cone) / std::cos(elevation);
  if (!(sine < 1.0)) return std::nullopt;
  const double half_width = std::asin(sine) + kAngleMargin;
  const double azimuth = std::atan2(to_center.y(), to_center.x());
  const double from = azimuth - half_width;
  const double to = azimuth + half_width;
  return std::pair<int, int>{
      SectorOf(PseudoAzimuth(std::cos(from), std::sin(from)), sectors),
      SectorOf(PseudoAzimuth(std::cos(to), std::sin(to)), sectors)};
}

}  // namespace

Scene::RayFan Scene::FanFrom(const Eigen::Vector3d& origin) const {
  RayFan fan(*this, origin);
  constexpr int kBins = RayFan::kBins;
  // Objects by index (targets after the static shapes) and their sectors,
  // nothing for all of them.
  std::vector<std::optional<std::pair<int, int>>> sectors;
  sectors.reserve(static_shapes_.size() + targets_.size());
  for (const std::optional<BoundingSphere>& bounds : static_bounds_) {
    sectors.push_back(bounds ? SectorsOf(*bounds, origin, kBins)
                             : std::nullopt);
  }
  for (const PlacedTarget& placed : placed_) {
    sectors.push_back(SectorsOf(placed.bounds, origin, kBins));
  }
  // The sectors' lists side by side, each in ascending object order: count,
  // then fill.
  auto for_each_sector = [&](const std::optional<std::pair<int, int>>& span,
                             auto&& visit) {
    if (!span) {
      for (int b = 0; b < kBins; ++b) visit(b);
      return;
    }
    for (int b = span->first;; b = (b + 1) % kBins) {
      visit(b);
      if (b == span->second) break;
    }
  };
  std::vector<int> count(kBins, 0);
  for (const auto& span : sectors) {
    for_each_sector(span, [&](int b) { ++count[b]; });
  }
  fan.bin_start_.assign(kBins + 1, 0);
  for (int b = 0; b < kBins; ++b) {
    fan.bin_start_[b + 1] = fan.bin_start_[b] + count[b];
  }
  fan.objects_.resize(fan.bin_start_[kBins]);
  std::vector<int> next(fan.bin_start_.begin(), fan.bin_start_.end() - 1);
  for (size_t object = 0; object < sectors.size(); ++object) {
    for_each_sector(sectors[object], [&](int b) {
      fan.objects_[next[b]++] = static_cast<int>(object);
    });
  }
  return fan;
}

std::optional<RayHit> Scene::RayFan::RayCast(const Eigen::Vector3d& direction,
                                             double min_range,
                                             double max_range) const {
  const Ray ray{origin_, direction};
  // A vertical ray has no azimuth: every object is tested.
  if (direction.x() == 0.0 && direction.y() == 0.0) {
    return scene_->RayCast(ray, min_range, max_range);
  }
  const int b = SectorOf(PseudoAzimuth(direction.x(), direction.y()), kBins);
  const int num_static = static_cast<int>(scene_->static_shapes_.size());
  std::optional<RayHit> hit;
  double nearest = max_range;
  for (int k = bin_start_[b]; k < bin_start_[b + 1]; ++k) {
    const int object = objects_[k];
    if (object < num_static) {
      scene_->CastAtStatic(object, ray, min_range, nearest, hit);
    } else {
      scene_->CastAtTarget(object - num_static, ray, min_range, nearest, hit);
    }
  }
  return hit;
}

}  // namespace uavtrack::sim

#include "lib/sim/shapes.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

#include "lib/sim/foliage.h"

namespace uavtrack::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The smallest candidate strictly inside (t_min, t_max). NaN candidates (from
// degenerate geometry) fail both comparisons and are ignored.
std::optional<double> NearestInRange(std::initializer_list<double> candidates,
                                     double t_min, double t_max) {
  double best = kInf;
  for (double t : candidates) {
    if (t > t_min && t < t_max && t < best) best = t;
  }
  if (best == kInf) return std::nullopt;
  return best;
}

}  // namespace

std::optional<double> Intersect(const Ray& ray, const HorizontalPlane& plane,
                                double t_min, double t_max) {
  if (ray.direction.z() == 0.0) return std::nullopt;
  const double t = (plane.height - ray.origin.z()) / ray.direction.z();
  return NearestInRange({t}, t_min, t_max);
}

std::optional<double> Intersect(const Ray& ray, const Box& box, double t_min,
                                double t_max) {
  // Slabs in the box's own frame: the ray is inside the box between the
  // latest entry into and the earliest exit from the three slabs.
  const Eigen::Quaterniond to_box = box.rotation.conjugate();
  const Eigen::Vector3d origin = to_box * (ray.origin - box.center);
  const Eigen::Vector3d direction = to_box * ray.direction;
  double enter = -kInf;
  double exit = kInf;
  for (int i = 0; i < 3; ++i) {
    const double h = box.half_extents[i];
    if (direction[i] == 0.0) {
      if (std::abs(origin[i]) > h) return std::nullopt;
      continue;
    }
    double near = (-h - origin[i]) / direction[i];
    double far = (h - origin[i]) / direction[i];
    if (near > far) std::swap(near, far);
    enter = std::max(enter, near);
    exit = std::min(exit, far);
  }
  if (enter > exit) return std::nullopt;
  return NearestInRange({enter, exit}, t_min, t_max);
}

std::optional<double> Intersect(const Ray& ray, const Cylinder& cylinder,
                                double t_min, double t_max) {
  const Eigen::Vector3d& axis = cylinder.axis;
  const Eigen::Vector3d offset = ray.origin - cylinder.center;
  const double offset_along = offset.dot(axis);
  const double direction_along = ray.direction.dot(axis);
  const Eigen::Vector3d offset_across = offset - offset_along * axis;
  const Eigen::Vector3d direction_across =
      ray.direction - direction_along * axis;
  const double r2 = cylinder.radius * cylinder.radius;
  const double h = cylinder.half_length;

  // Side: |offset_across + t * direction_across|^2 = r^2, kept where the
  // point lies between the caps. A ray parallel to the axis never crosses it.
  double side_near = kInf;
  double side_far = kInf;
  const double a = direction_across.squaredNorm();
  if (a > 0.0) {
    const double b = offset_across.dot(direction_across);
    const double c = offset_across.squaredNorm() - r2;
    const double discriminant = b * b - a * c;
    if (discriminant >= 0.0) {
      const double root = std::sqrt(discriminant);
      const double t0 = (-b - root) / a;
      const double t1 = (-b + root) / a;
      if (std::abs(offset_along + t0 * direction_along) <= h) side_near = t0;
      if (std::abs(offset_along + t1 * direction_along) <= h) side_far = t1;
    }
  }

  // Caps: the planes at +-h along the axis, kept within the radius.
  double cap_low = kInf;
  double cap_high = kInf;
  if (direction_along != 0.0) {
    auto cap = [&](double level) {
      const double t = (level - offset_along) / direction_along;
      const bool inside =
          (offset_across + t * direction_across).squaredNorm() <= r2;
      return inside ? t : kInf;
    };
    cap_low = cap(-h);
    cap_high = cap(h);
  }
  return NearestInRange({side_near, side_far, cap_low, cap_high}, t_min, t_max);
}

std::optional<double> Intersect(const Ray& ray, const Sphere& sphere,
                                double t_min, double t_max) {
  const Eigen::Vector3d offset = ray.origin - sphere.center;
  const double b = offset.dot(ray.direction);
  const double c = offset.squaredNorm() - sphere.radius * sphere.radius;
  const double discriminant = b * b - c;
  if (discriminant < 0.0) return std::nullopt;
  const double root = std::sqrt(discriminant);
  return NearestInRange({-b - root, -b + root}, t_min, t_max);
}

std::optional<double> Intersect(const Ray& ray, const Foliage& foliage,
                                double t_min, double t_max) {
  if (!foliage.clumps) return std::nullopt;
  return foliage.clumps->Intersect(ray, t_min, t_max);
}

std::optional<double> Intersect(const Ray& ray, const Shape& shape,
                                double t_min, double t_max) {
  return std::visit(
      [&](const auto& s) { return Intersect(ray, s, t_min, t_max); }, shape);
}

double Reflectivity(const Shape& shape) {
  return std::visit([](const auto& s) { return s.reflectivity; }, shape);
}

std::optional<BoundingSphere> BoundsOf(const Shape& shape) {
  struct Visitor {
    std::optional<BoundingSphere> operator()(const HorizontalPlane&) const {
      return std::nullopt;
    }
    std::optional<BoundingSphere> operator()(const Box& b) const {
      return BoundingSphere{b.center, b.half_extents.norm()};
    }
    std::optional<BoundingSphere> operator()(const Cylinder& c) const {
      return BoundingSphere{c.center, std::hypot(c.radius, c.half_length)};
    }
    std::optional<BoundingSphere> operator()(const Sphere& s) const {
      return BoundingSphere{s.center, s.radius};
    }
    std::optional<BoundingSphere> operator()(const Foliage& f) const {
      if (!f.clumps) return std::nullopt;
      return f.clumps->bounds();
    }
  };
  return std::visit(Visitor{}, shape);
}

bool MayIntersect(const Ray& ray, const BoundingSphere& bounds, double t_min,
                  double t_max) {
  // The sphere occupies t in [along - radius, along + radius] on the ray, and
  // the ray passes it at distance^2 = |to_center|^2 - along^2.
  const Eigen::Vector3d to_center = bounds.center - ray.origin;
  const double along = to_center.dot(ray.direction);
  if (along + bounds.radius < t_min || along - bounds.radius > t_max) {
    return false;
  }
  return to_center.squaredNorm() - along * along <=
         bounds.radius * bounds.radius;
}

}  // namespace uavtrack::sim

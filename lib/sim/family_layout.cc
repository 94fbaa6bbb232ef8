#include "lib/sim/family_layout.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace uavtrack::sim {
namespace {

// A footprint's core rectangle: centre, unit axes and half sizes.
struct Rect {
  Eigen::Vector2d center;
  Eigen::Vector2d axis[2];
  Eigen::Vector2d half;
};

Rect CoreOf(const Footprint& f) {
  const Eigen::Vector2d x(std::cos(f.yaw_rad), std::sin(f.yaw_rad));
  return Rect{f.center, {x, Eigen::Vector2d(-x.y(), x.x())}, f.half_size};
}

std::array<Eigen::Vector2d, 4> Corners(const Rect& r) {
  const Eigen::Vector2d a = r.half.x() * r.axis[0];
  const Eigen::Vector2d b = r.half.y() * r.axis[1];
  return {r.center + a + b, r.center + a - b, r.center - a - b, r.center - a + b};
}

double PointDistance(const Rect& r, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - r.center;
  const double u = std::max(std::abs(d.dot(r.axis[0])) - r.half.x(), 0.0);
  const double v = std::max(std::abs(d.dot(r.axis[1])) - r.half.y(), 0.0);
  return std::hypot(u, v);
}

// Whether the projections of the two rectangles onto `axis` are disjoint.
bool Separates(const Rect& a, const Rect& b, const Eigen::Vector2d& axis) {
  auto reach = [&](const Rect& r) {
    return r.half.x() * std::abs(r.axis[0].dot(axis)) + r.half.y() * std::abs(r.axis[1].dot(axis));
  };
  return std::abs((b.center - a.center).dot(axis)) > reach(a) + reach(b);
}

}  // namespace

double HorizontalDistance(const Footprint& a, const Footprint& b) {
  const Rect ra = CoreOf(a);
  const Rect rb = CoreOf(b);
  // Separating axes: two convex rectangles overlap unless one of their four
  // edge normals separates them; disjoint, they are nearest at a corner of
  // one of them.
  const bool overlap = !Separates(ra, rb, ra.axis[0]) && !Separates(ra, rb, ra.axis[1]) &&
                       !Separates(ra, rb, rb.axis[0]) && !Separates(ra, rb, rb.axis[1]);
  if (overlap) return 0.0;
  double nearest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& corner : Corners(ra)) nearest = std::min(nearest, PointDistance(rb, corner));
  for (const Eigen::Vector2d& corner : Corners(rb)) nearest = std::min(nearest, PointDistance(ra, corner));
  return std::max(nearest - a.radius - b.radius, 0.0);
}

bool SiteLayout::IsFree(const Footprint& candidate, double clearance) const {
  for (const Footprint& placed : placed_) {
    if (placed.bottom_z > candidate.top_z + clearance || candidate.bottom_z > placed.top_z + clearance) continue;
    if (HorizontalDistance(candidate, placed) < clearance) return false;
  }
  return true;
}

}  // namespace uavtrack::sim

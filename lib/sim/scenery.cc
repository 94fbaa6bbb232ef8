#include "lib/sim/scenery.h"

#include "lib/sim/triangle_wave.h"

namespace uavtrack::sim {
namespace {

constexpr double kBuildingReflectivity = 0.45;
constexpr double kTrunkRadius = 0.2;
constexpr double kBarkReflectivity = 0.3;
constexpr double kFoliageReflectivity = 0.15;
constexpr double kPoleRadius = 0.1;
constexpr double kPoleReflectivity = 0.5;
constexpr double kPersonRadius = 0.25;
constexpr double kPersonHeight = 1.75;
constexpr double kClothingReflectivity = 0.3;

Eigen::Vector3d OnGround(const Eigen::Vector2d& xy, double z) {
  return {xy.x(), xy.y(), z};
}

Cylinder Upright(const Eigen::Vector2d& base, double radius, double height,
                 double reflectivity) {
  return Cylinder{OnGround(base, height / 2), Eigen::Vector3d::UnitZ(), radius,
                  height / 2, reflectivity};
}

}  // namespace

HorizontalPlane Ground() { return HorizontalPlane{0.0, kGroundReflectivity}; }

Box Building(const Eigen::Vector2d& center, const Eigen::Vector2d& half_size,
             double height) {
  return Box{OnGround(center, height / 2),
             Eigen::Vector3d(half_size.x(), half_size.y(), height / 2),
             Eigen::Quaterniond::Identity(), kBuildingReflectivity};
}

std::vector<Shape> Tree(const Eigen::Vector2d& base, double trunk_height,
                        double crown_radius) {
  return {Trunk(base, trunk_height),
          Sphere{CrownCenter(base, trunk_height, crown_radius), crown_radius,
                 kFoliageReflectivity}};
}

Cylinder Trunk(const Eigen::Vector2d& base, double trunk_height) {
  return Upright(base, kTrunkRadius, trunk_height, kBarkReflectivity);
}

Eigen::Vector3d CrownCenter(const Eigen::Vector2d& base, double trunk_height,
                            double crown_radius) {
  // Two thirds of a radius above the trunk's top: the crown sits on the
  // trunk and hides its top.
  return OnGround(base, trunk_height + crown_radius * 2.0 / 3.0);
}

Cylinder Pole(const Eigen::Vector2d& base, double height) {
  return Upright(base, kPoleRadius, height, kPoleReflectivity);
}

Cylinder Pedestrian(const Eigen::Vector2d& position) {
  return Upright(position, kPersonRadius, kPersonHeight, kClothingReflectivity);
}

Eigen::Vector2d Walk::PositionAt(double t_s) const {
  const double length = (to - from).norm();
  if (length == 0.0) return from;
  // One period of the triangle wave is a walk there and back.
  return from + (to - from) * TriangleWave(speed_mps * t_s / (2.0 * length));
}

}  // namespace uavtrack::sim

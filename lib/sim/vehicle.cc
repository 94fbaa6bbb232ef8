#include "lib/sim/vehicle.h"

#include <cmath>

#include <Eigen/Geometry>

namespace uavtrack::sim {

double ParkingVehicle::AlongAt(double t_s) const {
  const double v = speed_mps;
  const double a = kVehicleAccelerationMps2;
  const double brake_s = v / a;
  const double brake_m = v * v / (2.0 * a);
  const double depart_s = arrive_s + park_s;
  if (t_s < arrive_s - brake_s) return park_at_m - brake_m - v * (arrive_s - brake_s - t_s);
  if (t_s < arrive_s) {
    const double before = arrive_s - t_s;
    return park_at_m - 0.5 * a * before * before;
  }
  if (t_s < depart_s) return park_at_m;
  if (t_s < depart_s + brake_s) {
    const double after = t_s - depart_s;
    return park_at_m + 0.5 * a * after * after;
  }
  return park_at_m + brake_m + v * (t_s - depart_s - brake_s);
}

std::optional<Box> ParkingVehicle::At(double t_s) const {
  const Eigen::Vector2d road = road_to - road_from;
  const double length = road.norm();
  const double along = AlongAt(t_s);
  if (!(length > 0.0) || !(along >= 0.0 && along <= length)) return std::nullopt;
  const Eigen::Vector2d heading = road / length;
  const Eigen::Vector2d at = road_from + along * heading;
  Box box;
  box.center = Eigen::Vector3d(at.x(), at.y(), size_m.z() / 2);
  box.half_extents = size_m / 2;
  box.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(heading.y(), heading.x()), Eigen::Vector3d::UnitZ()));
  box.reflectivity = reflectivity;
  return box;
}

}  // namespace uavtrack::sim

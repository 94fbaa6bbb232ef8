#include "lib/sim/sensor_mount.h"

#include <cmath>

#include <Eigen/Geometry>

namespace uavtrack::sim {

SensorMount InvertedUnderBody() {
  return SensorMount{Eigen::Vector3d(0.0, 0.0, -0.1), /*inverted=*/true};
}

std::vector<Shape> LandingGearAroundInvertedSensor() {
  std::vector<Shape> legs;
  for (const double side : {1.0, -1.0}) {
    legs.push_back(Box{Eigen::Vector3d(0.0, side * 0.25, 0.08), Eigen::Vector3d(0.005, 0.005, 0.04),
                       Eigen::Quaterniond::Identity(), 0.3});
  }
  return legs;
}

Pose SensorPose(const Pose& body_pose, const SensorMount& mount) {
  const Eigen::Quaterniond sensor_to_body =
      mount.inverted ? Eigen::Quaterniond(
                           Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                     : Eigen::Quaterniond::Identity();
  Pose sensor;
  sensor.position = body_pose.ToGlobal(mount.offset);
  sensor.orientation = (body_pose.orientation * sensor_to_body).normalized();
  return sensor;
}

}  // namespace uavtrack::sim

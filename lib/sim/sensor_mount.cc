#include "lib/sim/sensor_mount.h"

#include <cmath>

#include <Eigen/Geometry>

namespace uavtrack::sim {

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

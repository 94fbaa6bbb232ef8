// How the LiDAR sits on the observer: the sensor frame L relative to the
// observer's body frame (x forward, z up).
#ifndef UAVTRACK_SIM_SENSOR_MOUNT_H_
#define UAVTRACK_SIM_SENSOR_MOUNT_H_

#include <vector>

#include <Eigen/Core>

#include "lib/core/pose.h"
#include "lib/sim/shapes.h"

namespace uavtrack::sim {

struct SensorMount {
  // The sensor's origin in the body frame, metres.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  // Upside down, as in the paper: L is the body frame turned 180 degrees
  // about its x axis, so the Mid-360's -7..+52 degree band looks 7 degrees up
  // to 52 degrees down and sees targets below the observer.
  bool inverted = false;
};

// The paper's mounting: upside down, 10 cm below the body's centre.
SensorMount InvertedUnderBody();

// Two landing-gear legs, 1 cm thick, 25 cm to either side of an inverted
// sensor and reaching from 4 to 12 cm below it (+z in its frame L): inside
// its field of view, they return in every scan, as the observer's own
// airframe does on the real mounting. Shapes in L (LidarOptions::airframe).
std::vector<Shape> LandingGearAroundInvertedSensor();

// The pose of L in G for an observer body at `body_pose` (body frame in G).
Pose SensorPose(const Pose& body_pose, const SensorMount& mount);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SENSOR_MOUNT_H_

// Sensor poses shared by the simulator's tests.
#ifndef UAVTRACK_TESTS_SIM_TEST_POSES_H_
#define UAVTRACK_TESTS_SIM_TEST_POSES_H_

#include <cmath>

#include <Eigen/Geometry>

#include "lib/core/pose.h"

namespace uavtrack::sim {

// Yawed 90 degrees and pitched 30 degrees nose down, away from the origin:
// neither rotation is its own inverse, so a frame transform taken the wrong
// way round (the conjugate orientation) shows.
inline Pose YawedAndPitched() {
  Pose sensor;
  sensor.position = {2, -3, 10};
  sensor.orientation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitY());
  return sensor;
}

}  // namespace uavtrack::sim

#endif  // UAVTRACK_TESTS_SIM_TEST_POSES_H_

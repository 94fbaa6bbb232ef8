#include "lib/sim/sensor_mount.h"

#include <cmath>

#include "gtest/gtest.h"
#include "tests/testing/eigen_expect.h"

namespace uavtrack::sim {
namespace {

using testing_util::ExpectVectorNear;

Pose Body() {
  Pose body;
  body.position = {1, 2, 3};
  body.orientation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  return body;
}

TEST(SensorMountTest, UprightAtTheOriginIsTheBodyPose) {
  const Pose sensor = SensorPose(Body(), SensorMount{});
  ExpectVectorNear(sensor.position, Body().position);
  EXPECT_TRUE(sensor.orientation.isApprox(Body().orientation, 1e-12));
}

TEST(SensorMountTest, OffsetIsInTheBodyFrame) {
  // The body faces +y, so 1 m forward is +y in G.
  const Pose sensor = SensorPose(Body(), SensorMount{Eigen::Vector3d(1, 0, -0.5), false});
  ExpectVectorNear(sensor.position, Eigen::Vector3d(1, 3, 2.5));
}

TEST(SensorMountTest, InvertedTurnsTheSensorOverAboutItsX) {
  const Pose body = Body();
  const Pose sensor = SensorPose(body, SensorMount{Eigen::Vector3d::Zero(), true});
  ExpectVectorNear(sensor.orientation * Eigen::Vector3d::UnitX(),
             body.orientation * Eigen::Vector3d::UnitX());
  ExpectVectorNear(sensor.orientation * Eigen::Vector3d::UnitY(),
             -(body.orientation * Eigen::Vector3d::UnitY()));
  ExpectVectorNear(sensor.orientation * Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0, 0, -1));
}

}  // namespace
}  // namespace uavtrack::sim

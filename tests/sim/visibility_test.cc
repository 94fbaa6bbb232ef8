#include "lib/sim/visibility.h"

#include <cmath>

#include "gtest/gtest.h"
#include "lib/sim/sensor_mount.h"

namespace uavtrack::sim {
namespace {

constexpr double kRange = 40.0;

Target MakeTarget(int64_t id, const Eigen::Vector3d& position) {
  return Target{id, *MakeQuadrotor(1.0), position, 0.0};
}

Box Wall(double x) { return Box{{x, 0, 0}, {0.2, 5, 5}, Eigen::Quaterniond::Identity(), 0.5}; }

// Whether the first target of a scene made of `shapes` and `targets` is
// visible from an upright sensor at the origin.
bool FirstVisible(std::vector<Shape> shapes, std::vector<Target> targets,
                  const Pose& sensor = Pose(), double max_range = kRange) {
  const auto scene = Scene::Create(std::move(shapes), std::move(targets));
  EXPECT_TRUE(scene.ok());
  return IsTargetVisible(*scene, sensor, scene->targets().front(), max_range);
}

TEST(VisibilityTest, AClearTargetInTheFieldOfViewIsVisible) {
  EXPECT_TRUE(FirstVisible({}, {MakeTarget(1, {10, 0, 0})}));
  // Anything behind the target does not matter.
  EXPECT_TRUE(FirstVisible({Wall(15)}, {MakeTarget(1, {10, 0, 0})}));
}

TEST(VisibilityTest, SceneryOrAnotherTargetInBetweenHidesIt) {
  EXPECT_FALSE(FirstVisible({Wall(5)}, {MakeTarget(1, {10, 0, 0})}));
  EXPECT_FALSE(FirstVisible({}, {MakeTarget(1, {10, 0, 0}), MakeTarget(2, {5, 0, 0})}));
  // The other target beside the line of sight does not.
  EXPECT_TRUE(FirstVisible({}, {MakeTarget(1, {10, 0, 0}), MakeTarget(2, {5, 1, 0})}));
}

TEST(VisibilityTest, OutsideTheElevationBandOrRangeItIsNot) {
  // Elevations atan(z / 10): -5.7 and 50.2 degrees in, -8.5 and 53.5 out.
  EXPECT_TRUE(FirstVisible({}, {MakeTarget(1, {10, 0, -1})}));
  EXPECT_TRUE(FirstVisible({}, {MakeTarget(1, {0, 10, 12})}));
  EXPECT_FALSE(FirstVisible({}, {MakeTarget(1, {10, 0, -1.5})}));
  EXPECT_FALSE(FirstVisible({}, {MakeTarget(1, {-10, 0, 13.5})}));
  EXPECT_TRUE(FirstVisible({}, {MakeTarget(1, {24, 0, 0})}, Pose(), 25.0));
  EXPECT_FALSE(FirstVisible({}, {MakeTarget(1, {26, 0, 0})}, Pose(), 25.0));
}

TEST(VisibilityTest, TheInvertedSensorSeesBelowNotAbove) {
  Pose body;
  body.position = {0, 0, 14};
  const Pose inverted = SensorPose(body, SensorMount{Eigen::Vector3d::Zero(), true});
  const Pose upright = SensorPose(body, SensorMount{Eigen::Vector3d::Zero(), false});
  // 30 degrees below the horizon.
  const Target below = MakeTarget(1, {10, 0, 14 - 10 * std::tan(M_PI / 6)});
  EXPECT_TRUE(FirstVisible({}, {below}, inverted));
  EXPECT_FALSE(FirstVisible({}, {below}, upright));
  // 30 degrees above.
  const Target above = MakeTarget(1, {10, 0, 14 + 10 * std::tan(M_PI / 6)});
  EXPECT_FALSE(FirstVisible({}, {above}, inverted));
  EXPECT_TRUE(FirstVisible({}, {above}, upright));
}

}  // namespace
}  // namespace uavtrack::sim

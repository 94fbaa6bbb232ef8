#include "lib/sim/visibility.h"

#include <cmath>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/sim/mid360_pattern.h"
#include "lib/sim/sensor_mount.h"
#include "tests/sim/test_poses.h"
#include "tests/sim/test_targets.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::sim {
namespace {

using testing_util::IsOk;
using testing_util::StatusIs;

constexpr double kMinRange = 0.1;
constexpr double kRange = 40.0;

Box Wall(double x) { return Box{{x, 0, 0}, {0.2, 5, 5}, Eigen::Quaterniond::Identity(), 0.5}; }

// Whether the first target of a scene made of `shapes` and `targets` is
// visible from `sensor` (by default upright at the origin).
bool FirstVisible(std::vector<Shape> shapes, std::vector<Target> targets,
                  const Pose& sensor = Pose(), double max_range = kRange) {
  const auto scene = Scene::Create(std::move(shapes), std::move(targets));
  EXPECT_THAT(scene, IsOk());
  if (!scene.ok()) return false;
  const absl::StatusOr<bool> visible =
      IsTargetVisible(*scene, sensor, scene->targets().front(), kMinRange, max_range);
  EXPECT_THAT(visible, IsOk());
  return visible.value_or(false);
}

// The point `distance` metres from the sensor along L's direction at the
// given elevation and azimuth (degrees), in G.
Eigen::Vector3d AlongL(const Pose& sensor, double elevation_deg, double azimuth_deg,
                       double distance) {
  const double e = elevation_deg * kDegToRad;
  const double a = azimuth_deg * kDegToRad;
  return sensor.ToGlobal(
      distance * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)));
}

TEST(VisibilityTest, AClearTargetInTheFieldOfViewIsVisible) {
  EXPECT_TRUE(FirstVisible({}, {QuadrotorAt(1, {10, 0, 0})}));
  // Anything behind the target does not matter.
  EXPECT_TRUE(FirstVisible({Wall(15)}, {QuadrotorAt(1, {10, 0, 0})}));
}

TEST(VisibilityTest, SceneryOrAnotherTargetInBetweenHidesIt) {
  EXPECT_FALSE(FirstVisible({Wall(5)}, {QuadrotorAt(1, {10, 0, 0})}));
  EXPECT_FALSE(FirstVisible({}, {QuadrotorAt(1, {10, 0, 0}), QuadrotorAt(2, {5, 0, 0})}));
  // The other target beside the line of sight does not.
  EXPECT_TRUE(FirstVisible({}, {QuadrotorAt(1, {10, 0, 0}), QuadrotorAt(2, {5, 1, 0})}));
}

TEST(VisibilityTest, OutsideTheElevationBandOrRangeItIsNot) {
  // Elevations atan(z / 10): -5.7 and 50.2 degrees in, -8.5 and 53.5 out.
  EXPECT_TRUE(FirstVisible({}, {QuadrotorAt(1, {10, 0, -1})}));
  EXPECT_TRUE(FirstVisible({}, {QuadrotorAt(1, {0, 10, 12})}));
  EXPECT_FALSE(FirstVisible({}, {QuadrotorAt(1, {10, 0, -1.5})}));
  EXPECT_FALSE(FirstVisible({}, {QuadrotorAt(1, {-10, 0, 13.5})}));
  EXPECT_TRUE(FirstVisible({}, {QuadrotorAt(1, {24, 0, 0})}, Pose(), 25.0));
  EXPECT_FALSE(FirstVisible({}, {QuadrotorAt(1, {26, 0, 0})}, Pose(), 25.0));
}

TEST(VisibilityTest, InsideTheBlindZoneItIsNot) {
  // At the sensor itself the direction to the target is undefined; at 5 cm
  // the sensor cannot range it.
  EXPECT_FALSE(FirstVisible({}, {QuadrotorAt(1, {0, 0, 0})}));
  EXPECT_FALSE(FirstVisible({}, {QuadrotorAt(1, {0.05, 0, 0})}));
  EXPECT_TRUE(FirstVisible({}, {QuadrotorAt(1, {0.5, 0, 0})}));
}

TEST(VisibilityTest, TheInvertedSensorSeesBelowNotAbove) {
  Pose body;
  body.position = {0, 0, 14};
  const Pose inverted = SensorPose(body, SensorMount{Eigen::Vector3d::Zero(), true});
  const Pose upright = SensorPose(body, SensorMount{Eigen::Vector3d::Zero(), false});
  // 30 degrees below the horizon.
  const Target below = QuadrotorAt(1, {10, 0, 14 - 10 * std::tan(M_PI / 6)});
  EXPECT_TRUE(FirstVisible({}, {below}, inverted));
  EXPECT_FALSE(FirstVisible({}, {below}, upright));
  // 30 degrees above.
  const Target above = QuadrotorAt(1, {10, 0, 14 + 10 * std::tan(M_PI / 6)});
  EXPECT_FALSE(FirstVisible({}, {above}, inverted));
  EXPECT_TRUE(FirstVisible({}, {above}, upright));
}

TEST(VisibilityTest, TheFieldOfViewTurnsWithTheSensor) {
  // Points placed by p_G = orientation * p_L + position. With the inverse
  // rotation the first two would be judged at L elevations of 59.9 and -29.8
  // degrees (out of the band), the last two at 25.7 and 3.3 (in it).
  const Pose sensor = YawedAndPitched();
  EXPECT_TRUE(FirstVisible({}, {QuadrotorAt(1, AlongL(sensor, 40, 90, 10))}, sensor));
  EXPECT_TRUE(FirstVisible({}, {QuadrotorAt(1, AlongL(sensor, -5, 0, 10))}, sensor));
  EXPECT_FALSE(FirstVisible({}, {QuadrotorAt(1, AlongL(sensor, 60, 0, 10))}, sensor));
  EXPECT_FALSE(FirstVisible({}, {QuadrotorAt(1, AlongL(sensor, -30, 90, 10))}, sensor));
  // And the line of sight starts at the sensor's position: a wall across it
  // hides the first.
  const Eigen::Vector3d halfway = AlongL(sensor, 40, 90, 5);
  const Box across{halfway, {0.5, 0.5, 0.5}, Eigen::Quaterniond::Identity(), 0.5};
  EXPECT_FALSE(FirstVisible({across}, {QuadrotorAt(1, AlongL(sensor, 40, 90, 10))}, sensor));
}

TEST(VisibilityTest, RejectsABadPoseOrRange) {
  const auto scene = Scene::Create({}, {QuadrotorAt(1, {10, 0, 0})});
  ASSERT_THAT(scene, IsOk());
  const Target& target = scene->targets().front();
  Pose stretched;
  stretched.orientation.coeffs() *= 1.01;
  EXPECT_THAT(IsTargetVisible(*scene, stretched, target, kMinRange, kRange),
              StatusIs(absl::StatusCode::kInvalidArgument, "sensor pose quaternion is not unit"));
  EXPECT_THAT(IsTargetVisible(*scene, Pose(), target, -1.0, kRange),
              StatusIs(absl::StatusCode::kInvalidArgument, "min_range = -1"));
  EXPECT_THAT(IsTargetVisible(*scene, Pose(), target, kMinRange, 0.05),
              StatusIs(absl::StatusCode::kInvalidArgument, "max_range = 0.05: must be >= 0.1"));
  // Within core/pose.h's tolerance the pose is taken, normalised.
  Pose loose;
  loose.orientation.coeffs() *= 1.0009;
  EXPECT_THAT(IsTargetVisible(*scene, loose, target, kMinRange, kRange), IsOk());
}

}  // namespace
}  // namespace uavtrack::sim

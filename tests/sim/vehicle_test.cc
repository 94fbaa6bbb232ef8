#include "lib/sim/vehicle.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/sim/scenario.h"

namespace uavtrack::sim {
namespace {

// Along x from -80 m to +80 m, parking at x = 10 (90 m along) at t = 20 s
// for 25 s.
ParkingVehicle Car() {
  ParkingVehicle car;
  car.road_from = {-80.0, 5.0};
  car.road_to = {80.0, 5.0};
  car.speed_mps = 8.0;
  car.park_at_m = 90.0;
  car.arrive_s = 20.0;
  car.park_s = 25.0;
  return car;
}

TEST(VehicleTest, DrivesInBrakesParksPullsAwayAndLeaves) {
  const ParkingVehicle car = Car();
  // Braking takes v / a = 3.2 s over v^2 / 2a = 12.8 m.
  EXPECT_DOUBLE_EQ(car.AlongAt(20.0), 90.0);
  EXPECT_DOUBLE_EQ(car.AlongAt(30.0), 90.0);
  EXPECT_DOUBLE_EQ(car.AlongAt(45.0), 90.0);
  EXPECT_DOUBLE_EQ(car.AlongAt(20.0 - 3.2), 90.0 - 12.8);
  EXPECT_DOUBLE_EQ(car.AlongAt(20.0 - 3.2 - 5.0), 90.0 - 12.8 - 40.0);
  EXPECT_DOUBLE_EQ(car.AlongAt(45.0 + 3.2 + 1.0), 90.0 + 12.8 + 8.0);
  // Continuous, at most cruising speed, never backwards.
  double previous = car.AlongAt(0.0);
  for (double t = 0.01; t < 80.0; t += 0.01) {
    const double along = car.AlongAt(t);
    EXPECT_GE(along, previous - 1e-12);
    EXPECT_LE(along - previous, 8.0 * 0.01 + 1e-9);
    previous = along;
  }
  // On the road it faces along it; off it, it is gone.
  const std::optional<Box> parked = car.At(30.0);
  ASSERT_TRUE(parked.has_value());
  EXPECT_LT((parked->center - Eigen::Vector3d(10.0, 5.0, 0.75)).norm(), 1e-12);
  EXPECT_LT((parked->half_extents - Eigen::Vector3d(2.25, 0.9, 0.75)).norm(), 1e-12);
  EXPECT_LT((parked->rotation * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_FALSE(car.At(0.0).has_value());   // not yet on the road: 12.8 + 8 * 16.8 = 147 m before the spot
  EXPECT_FALSE(car.At(60.0).has_value());  // past its end
  ParkingVehicle diagonal = Car();
  diagonal.road_to = {-80.0 + 100.0, 5.0 + 100.0};
  const Eigen::Vector3d heading = diagonal.At(30.0)->rotation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(heading.x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(heading.y(), std::sqrt(0.5), 1e-12);
}

// A static map learns the parked car; then the car is gone and its spot
// returns nothing any more (only the ground under it).
TEST(VehicleTest, AParkedCarThatLeavesReturnsNothingFromItsSpot) {
  ScenarioSpec spec;
  spec.name = "car";
  spec.num_scans = 400;
  spec.observer = SwayingFlight(FixedPath({0, 0, 2.0}), HoverSway{.drift_amplitude_m = Eigen::Vector3d::Zero(),
                                                                   .tilt_amplitude_rad = 0.0,
                                                                   .yaw_rate_rad_per_s = 0.0});
  spec.scenery = {Ground()};
  ParkingVehicle car = Car();  // parked from 3 s to 23 s, gone at 33.4 s
  car.arrive_s = 3.0;
  car.park_s = 20.0;
  spec.vehicles = {car};
  absl::StatusOr<Scenario> scenario = Scenario::Create(spec, 1);
  ASSERT_TRUE(scenario.ok()) << scenario.status();
  const Box spot = *car.At(10.0);
  auto in_spot = [&](const SimFrame& frame) {
    int n = 0;
    for (const LidarPoint& p : frame.scan.points) {
      const Eigen::Vector3d g = frame.true_sensor_pose.ToGlobal(Eigen::Vector3d(p.x, p.y, p.z));
      const Eigen::Vector3d local = (g - spot.center).cwiseAbs() - spot.half_extents;
      n += local.maxCoeff() < 0.1 && g.z() > 0.3;  // not the ground under it
    }
    return n;
  };
  int parked = 0;
  int gone = 0;
  for (int k = 0; k < spec.num_scans; ++k) {
    absl::StatusOr<SimFrame> frame = scenario->Next();
    ASSERT_TRUE(frame.ok()) << frame.status();
    const double t = 0.1 * k;
    if (t >= 3.5 && t < 22.5) {
      EXPECT_GT(in_spot(*frame), 30) << "t " << t;
      ++parked;
    }
    if (t >= 35.0) {
      EXPECT_EQ(in_spot(*frame), 0) << "t " << t;
      ++gone;
    }
  }
  EXPECT_EQ(parked, 190);
  EXPECT_EQ(gone, 50);
}

}  // namespace
}  // namespace uavtrack::sim

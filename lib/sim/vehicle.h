// Cars: large moving objects that a static map must not keep. A car drives
// in along a straight road, parks for a while and drives away out of the
// scene; while it is parked it looks exactly like scenery, and the space it
// leaves behind must be forgotten.
#ifndef UAVTRACK_SIM_VEHICLE_H_
#define UAVTRACK_SIM_VEHICLE_H_

#include <optional>

#include <Eigen/Core>

#include "lib/sim/shapes.h"

namespace uavtrack::sim {

// Braking to park and pulling away, m/s^2: an unhurried driver.
inline constexpr double kVehicleAccelerationMps2 = 2.5;

struct ParkingVehicle {
  // The road, on the ground: the car appears at `road_from` and is gone
  // once its centre passes `road_to`. Both ends should lie beyond the
  // sensor's reach, so that the car drives into view rather than appears.
  Eigen::Vector2d road_from = Eigen::Vector2d::Zero();
  Eigen::Vector2d road_to = Eigen::Vector2d(100.0, 0.0);
  double speed_mps = 6.0;   // cruising, before braking and after pulling away
  double park_at_m = 50.0;  // the parking spot: distance of the car's centre from road_from
  // When the car comes to rest at the spot and for how long it stays there.
  // A negative arrival means it was already parked when the scenario began.
  double arrive_s = 10.0;
  double park_s = 30.0;
  Eigen::Vector3d size_m{4.5, 1.8, 1.5};  // length (along the road), width, height
  double reflectivity = 0.4;              // painted metal and glass

  // Where the car's centre is along the road at t_s, metres from road_from:
  // cruising, braking at kVehicleAccelerationMps2 to rest at park_at_m at
  // arrive_s, parked until arrive_s + park_s, pulling away at the same
  // rate, cruising on. Continuous, with a continuous speed. Negative before
  // the car reaches the road's start.
  double AlongAt(double t_s) const;

  // The car's box at t_s, facing along the road, standing on the ground
  // z = 0; nothing while its centre is off the road.
  std::optional<Box> At(double t_s) const;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_VEHICLE_H_

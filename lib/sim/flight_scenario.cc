#include "lib/sim/flight_scenario.h"

#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/sim/mid360_pattern.h"
#include "lib/sim/quadrotor.h"
#include "lib/sim/scene.h"
#include "lib/sim/scenery.h"
#include "lib/sim/sensor_mount.h"

namespace uavtrack::sim {
namespace {

// The observer holds station 14 m up with the drift and sway of a real
// hover: a few decimetres, a degree or two of tilt, and a slow turn.
constexpr double kHoverHeightM = 14.0;
constexpr double kYawRateRadPerS = 2.0 * kDegToRad;
constexpr double kTiltAmplitudeRad = 1.5 * kDegToRad;

double Sine(double amplitude, double period_s, double phase, double t_s) {
  return amplitude * std::sin(2.0 * M_PI * t_s / period_s + phase);
}

Pose ObserverBodyPose(double t_s) {
  Pose body;
  body.position =
      Eigen::Vector3d(Sine(0.3, 23.0, 0.0, t_s), Sine(0.25, 31.0, 1.0, t_s),
                      kHoverHeightM + Sine(0.15, 17.0, 2.0, t_s));
  const double roll = Sine(kTiltAmplitudeRad, 7.0, 0.0, t_s);
  const double pitch = Sine(kTiltAmplitudeRad, 11.0, 0.5, t_s);
  body.orientation =
      Eigen::AngleAxisd(kYawRateRadPerS * t_s, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return body;
}

// The sensor hangs upside down 10 cm below the body's centre.
SensorMount Mount() {
  return SensorMount{Eigen::Vector3d(0.0, 0.0, -0.1), /*inverted=*/true};
}

// Moves the mocap flight (recorded indoors: x 2.4-5.5 m, y 3.8-13.2 m, z
// 0.2-2.6 m) out to x = 14-17.5 m, where its long y side runs across the
// observer's line of sight, and 5 m up: the target flies 5-7.6 m above the
// ground, 6-9 m below the observer and 16-19 m from it.
Eigen::Vector3d TargetOffset() { return Eigen::Vector3d(12.0, -8.5, 5.0); }

// Two landing-gear legs, 1 cm thick, 25 cm to either side of the sensor and
// reaching from 4 to 12 cm below it (+z in the inverted sensor frame): inside
// its field of view, they return in every scan.
std::vector<Shape> LandingGear() {
  std::vector<Shape> legs;
  for (const double side : {1.0, -1.0}) {
    legs.push_back(Box{Eigen::Vector3d(0.0, side * 0.25, 0.08),
                       Eigen::Vector3d(0.005, 0.005, 0.04),
                       Eigen::Quaterniond::Identity(), 0.3});
  }
  return legs;
}

std::vector<Shape> SceneryAt(double t_s) {
  std::vector<Shape> shapes = {
      Ground(),
      // Stands between the observer and the near end of the target's beat
      // (mocap y < 5 m) and hides it there, about a fifth of the flight.
      Building({9.5, -5.8}, {1.5, 3.2}, 12.0),
      Building({-16.0, 10.0}, {6.0, 5.0}, 18.0),
      Building({31.0, 4.0}, {4.0, 10.0}, 9.0),
      Building({-4.0, -26.0}, {8.0, 4.0}, 15.0),
      Pole({11.0, 7.0}, 8.0),
      Pole({-9.0, -8.0}, 6.0),
      Pole({19.0, -14.0}, 8.0),
  };
  for (const std::vector<Shape>& tree :
       {Tree({21.0, 12.0}, 3.0, 2.5), Tree({-8.0, 16.0}, 2.5, 2.0),
        Tree({4.0, 21.0}, 3.0, 3.0), Tree({23.0, -13.0}, 2.5, 2.0)}) {
    shapes.insert(shapes.end(), tree.begin(), tree.end());
  }
  // Two people walking side by side, a metre apart, under the target's beat.
  for (const Walk& walk : {Walk{{15.0, -12.0}, {15.0, 8.0}, 1.1},
                           Walk{{16.0, -12.0}, {16.0, 8.0}, 1.1}}) {
    shapes.push_back(Pedestrian(walk.PositionAt(t_s)));
  }
  return shapes;
}

}  // namespace

absl::StatusOr<FlightScenario> FlightScenario::Create(
    const FlightOptions& options) {
  if (options.num_scans < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("num_scans = ", options.num_scans, ": must be >= 1"));
  }
  if (options.mocap_path.empty()) {
    return absl::InvalidArgumentError("mocap_path is empty");
  }
  UAVTRACK_ASSIGN_OR_RETURN(MocapTrack recorded,
                            MocapTrack::Load(options.mocap_path));
  LidarOptions lidar_options;
  lidar_options.seed = options.seed;
  lidar_options.airframe = LandingGear();
  UAVTRACK_ASSIGN_OR_RETURN(LidarModel lidar,
                            LidarModel::Create(lidar_options));
  UAVTRACK_ASSIGN_OR_RETURN(QuadrotorModel f450, MakeQuadrotor(1.0));
  UAVTRACK_ASSIGN_OR_RETURN(
      MocapTrack track, recorded.StartingAt(kFlightEpochNs, TargetOffset()));
  return FlightScenario(options.num_scans, std::move(track), std::move(f450),
                        std::move(lidar));
}

absl::StatusOr<SimFrame> FlightScenario::Next() {
  if (next_scan_ >= num_scans_) {
    return absl::OutOfRangeError(
        absl::StrCat("the flight has only ", num_scans_, " scans"));
  }
  const int64_t t_ns = kFlightEpochNs + next_scan_ * kMid360FramePeriodNs;
  const double t_s = next_scan_ * (kMid360FramePeriodNs * 1e-9);
  ++next_scan_;

  Target target;
  target.id = kFlightTargetId;
  target.model = target_model_;
  target.position = target_track_.PositionAtMirrored(t_ns);
  UAVTRACK_ASSIGN_OR_RETURN(const Scene scene,
                            Scene::Create(SceneryAt(t_s), {std::move(target)}));
  return RenderFrame(scene, SensorPose(ObserverBodyPose(t_s), Mount()), t_ns,
                     lidar_);
}

}  // namespace uavtrack::sim

#include "lib/sim/flight_scenario.h"

#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "lib/core/status_macros.h"
#include "lib/sim/mocap_track.h"
#include "lib/sim/observer_motion.h"
#include "lib/sim/scenery.h"
#include "lib/sim/sensor_mount.h"

namespace uavtrack::sim {
namespace {

// The observer holds station 14 m up with the drift and sway of a real
// hover (HoverSway's defaults: a few decimetres, 1.5 degrees of tilt, a turn
// of 2 degrees per second).
constexpr double kHoverHeightM = 14.0;

// Moves the mocap flight (recorded indoors: x 2.4-5.5 m, y 3.8-13.2 m, z
// 0.2-2.6 m) out to x = 14-17.5 m, where its long y side runs across the
// observer's line of sight, and 5 m up: the target flies 5-7.6 m above the
// ground, 6-9 m below the observer and 16-19 m from it.
Eigen::Vector3d TargetOffset() { return Eigen::Vector3d(12.0, -8.5, 5.0); }

std::vector<Shape> Scenery() {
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
  return shapes;
}

}  // namespace

absl::StatusOr<ScenarioSpec> FlightSpec(const std::string& mocap_path, int num_scans) {
  if (mocap_path.empty()) return absl::InvalidArgumentError("mocap_path is empty");
  UAVTRACK_ASSIGN_OR_RETURN(const MocapTrack recorded, MocapTrack::Load(mocap_path));
  // Started at the scenario's epoch and displaced once, so that a scan's
  // truth is the recording's interpolation at exactly the scan's time.
  UAVTRACK_ASSIGN_OR_RETURN(MocapTrack track, recorded.StartingAt(kScenarioEpochNs, TargetOffset()));
  ScenarioSpec spec;
  spec.name = "flight";
  spec.description =
      "one F450 on a real recorded flight 16-19 m from a hovering inverted Mid-360, visible in ~81% of 776 scans";
  spec.num_scans = num_scans;
  spec.observer = SwayingFlight(FixedPath({0.0, 0.0, kHoverHeightM}));
  spec.mount = InvertedUnderBody();
  spec.airframe = LandingGearAroundInvertedSensor();
  spec.scenery = Scenery();
  // Two people walking side by side, a metre apart, under the target's beat.
  spec.pedestrians = {Walk{{15.0, -12.0}, {15.0, 8.0}, 1.1}, Walk{{16.0, -12.0}, {16.0, 8.0}, 1.1}};
  spec.targets = {ScenarioTarget{kFlightTargetId, 1.0, 0.0, RecordedPath(std::move(track), Eigen::Vector3d::Zero())}};
  return spec;
}

absl::StatusOr<Scenario> CreateFlightScenario(const FlightOptions& options) {
  UAVTRACK_ASSIGN_OR_RETURN(ScenarioSpec spec, FlightSpec(options.mocap_path, options.num_scans));
  return Scenario::Create(std::move(spec), options.seed);
}

}  // namespace uavtrack::sim

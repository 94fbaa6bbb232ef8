#include "lib/sim/scenario_presets.h"

#include <cmath>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "lib/core/status_macros.h"
#include "lib/sim/flight_scenario.h"
#include "lib/sim/mocap_track.h"
#include "lib/sim/observer_motion.h"
#include "lib/sim/sensor_mount.h"

namespace uavtrack::sim {
namespace {

// The observer's commanded height in sc1-sc4: the ground, 12 m below the
// sensor, lies beyond the detector's default h_min (-10 m), as in flight.
constexpr double kObserverHeightM = 12.0;

// A neighbourhood at 14-30 m from the observer: the false-positive sources
// the paper names (building edges, pedestrians) and trees and poles between
// them, the same in every tracking scenario.
std::vector<Shape> Surroundings() {
  std::vector<Shape> shapes = {
      Ground(),
      Building({-20.0, 12.0}, {5.0, 6.0}, 15.0),
      Building({24.0, 6.0}, {4.0, 9.0}, 10.0),
      Building({2.0, -24.0}, {10.0, 4.0}, 14.0),
      Building({-22.0, -14.0}, {4.0, 4.0}, 8.0),
      Pole({12.0, 14.0}, 8.0),
      Pole({-12.0, -3.0}, 6.0),
      Pole({15.0, -9.0}, 8.0),
      Pole({-6.0, 18.0}, 7.0),
  };
  for (const std::vector<Shape>& tree :
       {Tree({18.0, 16.0}, 3.0, 2.5), Tree({-14.0, 20.0}, 2.5, 2.0), Tree({8.0, 22.0}, 3.0, 3.0),
        Tree({17.0, -16.0}, 2.5, 2.0), Tree({-16.0, 2.0}, 3.0, 2.5)}) {
    shapes.insert(shapes.end(), tree.begin(), tree.end());
  }
  return shapes;
}

// What every tracking scenario shares: the observer, its sensor and
// airframe, the surroundings, two people strolling under the targets.
ScenarioSpec TrackingBase(std::string name, std::string description, int num_scans) {
  ScenarioSpec spec;
  spec.name = std::move(name);
  spec.description = std::move(description);
  spec.num_scans = num_scans;
  spec.observer = SwayingFlight(FixedPath({0.0, 0.0, kObserverHeightM}));
  spec.mount = InvertedUnderBody();
  spec.airframe = LandingGearAroundInvertedSensor();
  spec.scenery = Surroundings();
  spec.pedestrians = {Walk{{-8.0, 9.0}, {8.0, 9.0}, 1.2}, Walk{{7.0, 10.0}, {-7.0, 10.0}, 1.0}};
  return spec;
}

// Sc-I: both targets patrol lines across the observer's view behind a tower
// 3.5 m away that rises above the observer: each pass behind it, at the
// middle of the patrol where they fly fastest (2.0 and 2.4 m/s), is a
// detection gap of 3-4 s, every 15 s and 13 s. Their patrols, 2.5 m apart in y and 1 m in height, also
// take them past each other.
ScenarioSpec Occlusion(int num_scans) {
  ScenarioSpec spec = TrackingBase(
      "sc1-occlusion", "two F450s patrolling behind a tower: detection gaps of 3-5 s", num_scans);
  spec.scenery.push_back(Building({0.0, 3.5}, {1.5, 0.6}, 16.0));
  spec.targets = {
      ScenarioTarget{1, 1.0, 0.3, PatrolPath({-10.0, 7.0, 9.0}, {10.0, 7.0, 9.0}, 1.3, 0.1)},
      ScenarioTarget{2, 1.0, -0.4, PatrolPath({10.0, 9.5, 10.0}, {-10.0, 9.5, 10.0}, 1.5, 0.3)},
  };
  return spec;
}

// Sc-II: both targets ride one patrol line 7 m away (1.5 m/s on average) while weaving
// around it in opposite phase, swapping sides every 6 s, 0.5 m apart in
// height: always within 2.7 m of each other, 28 crossings.
ScenarioSpec Crossings(int num_scans) {
  ScenarioSpec spec = TrackingBase(
      "sc2-crossings", "two F450s weaving around one line, always < 3 m apart, crossing every 6 s", num_scans);
  const TargetPath line = PatrolPath({-9.0, 7.0, 8.5}, {9.0, 7.0, 8.5}, 1.5, 0.5);
  const Eigen::Vector3d weave(0.0, 1.3, 0.0);
  constexpr double kWeavePeriodS = 12.0;
  spec.targets = {
      ScenarioTarget{1, 1.0, 0.0,
                     Sum(Sum(line, Oscillation(weave, kWeavePeriodS)), FixedPath({0.0, 0.0, 0.25}))},
      ScenarioTarget{2, 1.0, 0.8,
                     Sum(Sum(line, Oscillation(-weave, kWeavePeriodS)), FixedPath({0.0, 0.0, -0.25}))},
  };
  return spec;
}

// Sc-III: two real recorded flights on opposite sides of the observer, 9-15 m
// from it and never within 16 m of each other.
absl::StatusOr<ScenarioSpec> Separated(int num_scans, const std::string& mocap_dir) {
  ScenarioSpec spec = TrackingBase(
      "sc3-separated", "two F450s on real recorded flights on either side of the observer, always > 5 m apart",
      num_scans);
  UAVTRACK_ASSIGN_OR_RETURN(MocapTrack holybro, MocapTrack::Load(mocap_dir + "/holybro_track_1.csv"));
  UAVTRACK_ASSIGN_OR_RETURN(MocapTrack autel, MocapTrack::Load(mocap_dir + "/autel_track_1.csv"));
  // holybro: x 2.4-5.5, y 3.8-13.2 -> x 8.0-11.1, y -4.7..4.7; autel: x
  // 1.3-4.9, y 1.3-13.2 -> x -12.7..-9.1, y -5.9..6.0; both 6-9 m up. The
  // autel flight starts 12 s into its recording, out of step with the other.
  spec.targets = {
      ScenarioTarget{1, 1.0, 0.0, RecordedPath(std::move(holybro), {5.6, -8.5, 6.5})},
      ScenarioTarget{2, 1.0, 0.5, RecordedPath(std::move(autel), {-14.0, -7.2, 6.0}, 12.0)},
  };
  return spec;
}

// Sc-IV: a figure-eight and a circle of different periods around the same
// area, 6-16 m from an observer that cruises back and forth at 0.3 m/s: the
// targets come close now and then, at whatever range their paths meet.
ScenarioSpec Moderate(int num_scans) {
  ScenarioSpec spec = TrackingBase(
      "sc4-moderate", "a figure-eight and a circle meeting now and then at varying ranges; observer cruising",
      num_scans);
  spec.observer =
      SwayingFlight(PatrolPath({-3.0, 0.0, kObserverHeightM}, {3.0, 0.0, kObserverHeightM}, 0.3, 0.5));
  spec.targets = {
      ScenarioTarget{1, 1.0, 0.0, FigureEightPath({0.0, 9.0, 8.0}, 9.0, 6.0, 45.0)},
      ScenarioTarget{2, 1.0, 1.0, CirclePath({2.0, 9.0, 8.8}, 4.5, -33.0, M_PI)},
  };
  return spec;
}

int LengthOr(int num_scans, int preset_length) { return num_scans > 0 ? num_scans : preset_length; }

}  // namespace

const std::vector<std::string>& ScenarioPresetNames() {
  static const auto* names = new std::vector<std::string>{"flight", "sc1-occlusion", "sc2-crossings",
                                                          "sc3-separated", "sc4-moderate"};
  return *names;
}

const std::vector<std::string>& TrackingScenarioNames() {
  static const auto* names =
      new std::vector<std::string>{"sc1-occlusion", "sc2-crossings", "sc3-separated", "sc4-moderate"};
  return *names;
}

absl::StatusOr<ScenarioSpec> MakeScenarioPreset(absl::string_view name, const PresetOptions& options) {
  if (options.num_scans < 0) {
    return absl::InvalidArgumentError(absl::StrCat("num_scans = ", options.num_scans, ": must be >= 0"));
  }
  const int n = options.num_scans;
  if (name == "flight") return FlightSpec(options.mocap_dir + "/holybro_track_1.csv", LengthOr(n, 776));
  if (name == "sc1-occlusion") return Occlusion(LengthOr(n, 968));
  if (name == "sc2-crossings") return Crossings(LengthOr(n, 1708));
  if (name == "sc3-separated") return Separated(LengthOr(n, 832), options.mocap_dir);
  if (name == "sc4-moderate") return Moderate(LengthOr(n, 1305));
  return absl::NotFoundError(absl::StrCat("scenario \"", name, "\": unknown; known scenarios: ",
                                          absl::StrJoin(ScenarioPresetNames(), ", ")));
}

}  // namespace uavtrack::sim

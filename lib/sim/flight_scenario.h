// The scenario "flight": a stand-in for the paper's real-world detection
// experiment (Sec. IV-A). An observer quadrotor hovers about 14 m up with an
// inverted Mid-360 while one F450-class target flies a real recorded
// trajectory 16-19 m away, 6-9 m below it; 776 scans at 10 Hz. The target is
// visible (IsTargetVisible) in about 81 % of the scans, as in the paper (628
// of 776), because a building hides one end of its beat, never by decree.
// Around them: more buildings, trees, poles, two pedestrians walking side by
// side under the target, and two landing-gear legs of the observer next to
// the sensor. The target keeps a constant heading: the recording has
// positions only.
#ifndef UAVTRACK_SIM_FLIGHT_SCENARIO_H_
#define UAVTRACK_SIM_FLIGHT_SCENARIO_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "lib/sim/scenario.h"

namespace uavtrack::sim {

inline constexpr int64_t kFlightTargetId = 1;

struct FlightOptions {
  uint64_t seed = 1;  // of the LiDAR's range noise; the motion is fixed
  int num_scans = 776;
  // The target's recorded motion: holybro_track_1.csv (a Holybro X500, the
  // F450's size class). A track shorter than the flight is played forwards
  // and backwards (MocapTrack::PositionAtMirrored).
  std::string mocap_path;
};

// The flight as a scenario spec ("flight"). InvalidArgument for an empty
// mocap_path; the errors of MocapTrack::Load.
absl::StatusOr<ScenarioSpec> FlightSpec(const std::string& mocap_path, int num_scans = 776);

// Scenario::Create(FlightSpec(...), options.seed), with its errors.
absl::StatusOr<Scenario> CreateFlightScenario(const FlightOptions& options);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_FLIGHT_SCENARIO_H_

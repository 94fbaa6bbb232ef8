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
#include <utility>

#include "absl/status/statusor.h"
#include "lib/sim/lidar_model.h"
#include "lib/sim/mocap_track.h"
#include "lib/sim/quadrotor.h"
#include "lib/sim/sim_frame.h"

namespace uavtrack::sim {

// Scan k is stamped kFlightEpochNs + k * 100 ms.
inline constexpr int64_t kFlightEpochNs = 1'700'000'000'000'000'000;
inline constexpr int64_t kFlightTargetId = 1;

struct FlightOptions {
  uint64_t seed = 1;  // of the LiDAR's range noise; the motion is fixed
  int num_scans = 776;
  // The target's recorded motion: holybro_track_1.csv (a Holybro X500, the
  // F450's size class). A track shorter than the flight is played forwards
  // and backwards (MocapTrack::PositionAtMirrored).
  std::string mocap_path;
};

class FlightScenario {
 public:
  // InvalidArgument for num_scans < 1 or an empty mocap_path; the errors of
  // MocapTrack::Load.
  static absl::StatusOr<FlightScenario> Create(const FlightOptions& options);

  int num_scans() const { return num_scans_; }

  // The next scan with its truth; OutOfRange once num_scans have been made.
  absl::StatusOr<SimFrame> Next();

 private:
  FlightScenario(int num_scans, MocapTrack target_track,
                 QuadrotorModel target_model, LidarModel lidar)
      : num_scans_(num_scans),
        target_track_(std::move(target_track)),
        target_model_(std::move(target_model)),
        lidar_(std::move(lidar)) {}

  int num_scans_;
  MocapTrack target_track_;  // in G, starting at kFlightEpochNs
  QuadrotorModel target_model_;
  LidarModel lidar_;
  int next_scan_ = 0;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_FLIGHT_SCENARIO_H_

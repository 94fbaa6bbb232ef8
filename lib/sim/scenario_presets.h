// The named scenarios every experiment, test and benchmark can ask for, each
// deterministic from a seed: the paper's real-world flight stand-in and its
// four two-UAV tracking scenarios (Sec. IV-B). The paper's tracking runs
// used Gazebo and give only each scenario's purpose and length; the geometry
// here is ours, chosen to meet that purpose, and the measured facts
// (separations, ranges, gaps, returns) are in docs/experiments.md.
//
// Common to sc1-sc4: an observer hovering 12 m up with the paper's inverted
// Mid-360 and landing gear (sc4: cruising slowly back and forth), two F450
// targets 5-16 m away and 2-5 m below it, so that they give the 1-5 returns
// per scan (means per target) that the simulation configurations A_s-C_s
// (min_pts 2-3) need, a ground well below the detector's h_min, and around
// them buildings, trees, poles and walking pedestrians: the clutter the
// paper names.
#ifndef UAVTRACK_SIM_SCENARIO_PRESETS_H_
#define UAVTRACK_SIM_SCENARIO_PRESETS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "lib/sim/scenario.h"

namespace uavtrack::sim {

struct PresetOptions {
  // The directory of the recorded flights (data/mocap): "flight" and
  // sc3-separated replay them.
  std::string mocap_dir;
  // 0: the preset's own length (776, 968, 1708, 832, 1305); otherwise that
  // many scans of the same motion (a quick run plays a prefix).
  int num_scans = 0;
};

// "flight", "sc1-occlusion", "sc2-crossings", "sc3-separated",
// "sc4-moderate", in that order.
const std::vector<std::string>& ScenarioPresetNames();

// The four tracking scenarios (sc1-sc4), in the paper's order.
const std::vector<std::string>& TrackingScenarioNames();

// NotFound listing the known names; InvalidArgument for num_scans < 0; the
// errors of MocapTrack::Load.
absl::StatusOr<ScenarioSpec> MakeScenarioPreset(absl::string_view name, const PresetOptions& options);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SCENARIO_PRESETS_H_

// The scenario families' experiment: every family (lib/sim/scenario_family.h)
// over two named sets of seeds, the tuning seeds (the only ones any default
// was chosen on) and the report seeds (never looked at while tuning), each
// scenario run end to end in memory by RunFamilyScenario with every detector
// configuration and both association methods. The paper's five scenarios
// can join as one more group, with report seeds only.
#ifndef UAVTRACK_EXPERIMENT_FAMILY_EXPERIMENT_H_
#define UAVTRACK_EXPERIMENT_FAMILY_EXPERIMENT_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/experiment/family_run.h"
#include "lib/sim/scenario_family.h"
#include "lib/config/tracker_config.h"

namespace uavtrack::experiment {

// The group of the paper's scenarios (flight, sc1-sc4) in the results.
inline constexpr char kPaperScenarioGroup[] = "paper";

enum class SeedSet { kTuning, kReport };

struct FamilyExperimentOptions {
  std::vector<std::string> families;       // empty: all of sim::ScenarioFamilyNames()
  std::vector<uint64_t> tuning_seeds;
  std::vector<uint64_t> report_seeds;
  bool paper_scenarios = true;             // the paper's five, seed = the first report seed
  std::vector<NamedDetector> detectors;
  v1::TrackerConfig tracker;
  // Every detector's detections are tracked with each of these.
  std::vector<v1::AssociationMethod> associations = {v1::ASSOCIATION_HUNGARIAN, v1::ASSOCIATION_JPDA};
  std::string mocap_dir;
  int num_scans = 0;                       // 0: each scenario's own length
  int jobs = 1;
  // Called from the worker threads, one at a time, after each scenario.
  std::function<void(size_t done, size_t total)> progress;
};

struct FamilyScenarioResult {
  std::string group;  // the family, or kPaperScenarioGroup
  uint64_t seed = 0;
  SeedSet set = SeedSet::kReport;
  FamilyRun run;
};

struct FamilyExperimentResults {
  FamilyExperimentOptions options;  // as run (progress dropped)
  std::vector<FamilyScenarioResult> scenarios;  // groups in order, tuning seeds first
};

// Errors of the scenarios and runs, naming the scenario; InvalidArgument for
// no detector, a seed in both sets, or jobs < 1.
absl::StatusOr<FamilyExperimentResults> RunFamilyExperiment(const FamilyExperimentOptions& options);

}  // namespace uavtrack::experiment

#endif  // UAVTRACK_EXPERIMENT_FAMILY_EXPERIMENT_H_

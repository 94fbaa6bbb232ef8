// Plays a whole scenario into a recorded log (io/recorded_log.h), measuring
// it on the way: the one loop behind uavtrack_simulate and the experiments.
#ifndef UAVTRACK_SIM_SCENARIO_LOG_H_
#define UAVTRACK_SIM_SCENARIO_LOG_H_

#include <functional>
#include <string>

#include "absl/status/statusor.h"
#include "lib/sim/scenario.h"
#include "lib/sim/scenario_stats.h"

namespace uavtrack::sim {

// Renders every remaining scan of `scenario` into a log in `dir` (replacing
// one there when `overwrite`), calling `progress(done, total)` after each
// scan if set. The errors of the scenario and of RecordedLogWriter.
absl::StatusOr<ScenarioStats> RecordScenario(Scenario& scenario, const std::string& dir, bool overwrite,
                                             const std::function<void(size_t, size_t)>& progress = {});

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SCENARIO_LOG_H_

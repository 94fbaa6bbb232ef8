#include "lib/sim/scenario_log.h"

#include "lib/core/status_macros.h"
#include "lib/io/recorded_log.h"

namespace uavtrack::sim {

absl::StatusOr<ScenarioStats> RecordScenario(Scenario& scenario, const std::string& dir, bool overwrite,
                                             const std::function<void(size_t, size_t)>& progress) {
  io::RecordedLogWriter::Options write;
  write.overwrite = overwrite;
  UAVTRACK_ASSIGN_OR_RETURN(io::RecordedLogWriter writer, io::RecordedLogWriter::Create(dir, write));
  ScenarioStats stats;
  const size_t total = static_cast<size_t>(scenario.num_scans());
  for (size_t k = 0; k < total; ++k) {
    UAVTRACK_ASSIGN_OR_RETURN(const SimFrame frame, scenario.Next());
    UAVTRACK_RETURN_IF_ERROR(writer.Add(frame.scan, frame.sensor_pose, frame.truth));
    stats.Add(frame);
    if (progress) progress(k + 1, total);
  }
  UAVTRACK_RETURN_IF_ERROR(writer.Finish());
  return stats;
}

}  // namespace uavtrack::sim

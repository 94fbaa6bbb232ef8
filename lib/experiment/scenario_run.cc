#include "lib/experiment/scenario_run.h"

#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/core/status_prefix.h"
#include "lib/io/recorded_log.h"
#include "lib/sim/scenario_log.h"

namespace uavtrack::experiment {
namespace {

void Report(const ScenarioRunOptions& options, const std::string& phase, size_t done, size_t total) {
  if (options.progress) options.progress(phase, done, total);
}

absl::Status Simulate(sim::ScenarioSpec spec, const ScenarioRunOptions& options, ScenarioRun& run) {
  UAVTRACK_ASSIGN_OR_RETURN(sim::Scenario scenario, sim::Scenario::Create(std::move(spec), options.seed));
  UAVTRACK_ASSIGN_OR_RETURN(run.stats, sim::RecordScenario(scenario, options.log_dir, /*overwrite=*/true,
                                                           [&](size_t done, size_t total) {
                                                             Report(options, "simulate", done, total);
                                                           }));
  return absl::OkStatus();
}

absl::Status DetectAndTrack(const ScenarioRunOptions& options, ScenarioRun& run) {
  UAVTRACK_ASSIGN_OR_RETURN(const io::RecordedLog log, io::RecordedLog::Open(options.log_dir));
  run.truth = log.AllTruth();
  for (size_t i = 0; i < log.size(); ++i) run.sensor_poses.push_back({log.TimeNs(i), log.PoseAt(i)});
  eval::ReplayOptions replay;
  replay.match = options.match;
  replay.sensor_id = "mid360-sim";
  replay.progress = [&](size_t done, size_t total) { Report(options, "detect", done, total); };
  std::vector<v1::DetectorConfig> configs;
  for (const NamedDetector& detector : options.detectors) {
    run.detector_names.push_back(detector.name);
    configs.push_back(detector.config);
  }
  UAVTRACK_ASSIGN_OR_RETURN(run.detection, eval::ReplayDetectors(log, configs, replay));

  const std::vector<int64_t> scan_times = log.ScanTimes();
  const size_t total = run.detection.size() * options.associations.size();
  for (size_t d = 0; d < run.detection.size(); ++d) {
    const eval::DetectorReplay& detector = run.detection[d];
    for (const v1::AssociationMethod method : options.associations) {
      TrackingRun tracking;
      tracking.detector = run.detector_names[d];
      tracking.association = method;
      v1::TrackerConfig config = options.tracker;
      config.set_association(method);
      UAVTRACK_ASSIGN_OR_RETURN(tracking.replay, eval::ReplayTracker(scan_times, detector.detections, config));
      UAVTRACK_ASSIGN_OR_RETURN(tracking.mot, eval::EvaluateMot(run.truth, tracking.replay.tracks, options.mot));
      run.tracking.push_back(std::move(tracking));
      Report(options, "track", run.tracking.size(), total);
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<ScenarioRun> RunScenario(sim::ScenarioSpec spec, const ScenarioRunOptions& options) {
  ScenarioRun run;
  run.name = spec.name;
  run.num_scans = spec.num_scans;
  if (options.log_dir.empty()) return WithPrefix(run.name, absl::InvalidArgumentError("log_dir is empty"));
  if (absl::Status s = Simulate(std::move(spec), options, run); !s.ok()) return WithPrefix(run.name, s);
  if (absl::Status s = DetectAndTrack(options, run); !s.ok()) return WithPrefix(run.name, s);
  return run;
}

}  // namespace uavtrack::experiment

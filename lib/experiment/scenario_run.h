// One scenario of the paper's experiments, end to end: simulate it into a
// recorded log, run every detector configuration over the log, run the
// tracker with every association method over each configuration's
// detections, and score all of it. The log on disk is the one the tools read,
// so every figure of the report can be reproduced scan by scan with
// uavtrack_detect and uavtrack_track.
#ifndef UAVTRACK_EXPERIMENT_SCENARIO_RUN_H_
#define UAVTRACK_EXPERIMENT_SCENARIO_RUN_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/core/ground_truth.h"
#include "lib/core/trajectory.h"
#include "lib/config/detector_config.h"
#include "lib/eval/detector_replay.h"
#include "lib/eval/mot_metrics.h"
#include "lib/eval/tracker_replay.h"
#include "lib/sim/scenario.h"
#include "lib/sim/scenario_stats.h"
#include "lib/config/tracker_config.h"

namespace uavtrack::experiment {

// A detector configuration under the name the tables give it ("MR", or
// "MR min_pts 1 L3 off" in a sweep).
struct NamedDetector {
  std::string name;
  v1::DetectorConfig config;
};

struct ScenarioRunOptions {
  std::string log_dir;  // written, replacing a log already there
  uint64_t seed = 1;    // of the sensor noise
  std::vector<NamedDetector> detectors;
  // Tracker runs: each association method over each detector's detections,
  // with `tracker` otherwise. Empty: detection only.
  std::vector<v1::AssociationMethod> associations;
  v1::TrackerConfig tracker;
  eval::DetectionMatchOptions match;
  eval::MotOptions mot;
  // Called with a short phase name ("simulate", "detect", "track") and
  // (done, total) steps of that phase, for progress lines. May be called
  // from the calling thread only.
  std::function<void(const std::string&, size_t, size_t)> progress;
};

struct TrackingRun {
  std::string detector;  // NamedDetector::name
  v1::AssociationMethod association = v1::ASSOCIATION_JPDA;
  eval::TrackerReplay replay;
  eval::MotMetrics mot;
};

struct ScenarioRun {
  std::string name;
  int num_scans = 0;
  sim::ScenarioStats stats;   // what the simulated recording turned out to be
  std::vector<TargetTruth> truth;
  std::vector<StampedPose> sensor_poses;        // the ego pose (L in G) of every scan, in scan order
  std::vector<std::string> detector_names;      // per detector, in order
  std::vector<eval::DetectorReplay> detection;  // per detector, in order
  std::vector<TrackingRun> tracking;            // detector-major, then association
};

// Errors of the simulator, the log writer and reader, the detectors, the
// tracker and the metrics, prefixed with the scenario's name.
absl::StatusOr<ScenarioRun> RunScenario(sim::ScenarioSpec spec, const ScenarioRunOptions& options);

}  // namespace uavtrack::experiment

#endif  // UAVTRACK_EXPERIMENT_SCENARIO_RUN_H_

// One scenario of a scenario family (lib/sim/scenario_family.h), end to end
// in memory: simulate it scan by scan, give every scan to each detector
// configuration as it is rendered, score the detections against the exact
// truth, track each configuration's detections with each association
// method and score the tracks. Nothing is written to disk: a family run is
// many scenarios, and any of them is re-made exactly by
// `uavtrack_simulate --family F --seed S` for the tools to replay.
#ifndef UAVTRACK_EXPERIMENT_FAMILY_RUN_H_
#define UAVTRACK_EXPERIMENT_FAMILY_RUN_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/detect/static_scene_map.h"
#include "lib/eval/detection_metrics.h"
#include "lib/eval/mot_metrics.h"
#include "lib/experiment/scenario_run.h"
#include "lib/sim/scenario.h"
#include "lib/sim/scenario_stats.h"
#include "lib/config/tracker_config.h"

namespace uavtrack::experiment {

// A target holding still for a while (ScenarioTarget's hover phase), in
// seconds from the scenario's first scan.
struct HoverInterval {
  int64_t target_id = 0;
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct FamilyRunOptions {
  uint64_t noise_seed = 1;  // of the simulated sensor
  std::vector<NamedDetector> detectors;
  std::vector<v1::AssociationMethod> associations;  // empty: detection only
  v1::TrackerConfig tracker;
  eval::DetectionMatchOptions match;
  eval::MotOptions mot;
  // False detections are also counted over the scans of the first
  // `early_s` seconds: what a detector does before it knows the scene (a
  // static-scene model's warm-up of 5 s and the 5 s after it).
  double early_s = 10.0;
  // Scored per tracking run (FamilyTracking::hovers).
  std::vector<HoverInterval> hovers;
};

// How the tracker held a hovering target: over the scans of the hover, the
// distinct tracks CLEAR MOT's matching gave the target, and the share of
// those scans in which it had one. The matching, not mere proximity: another
// target's track passing within the threshold stays that target's.
struct HoverOutcome {
  HoverInterval hover;
  int track_ids = 0;
  double covered = 0.0;
};

struct FamilyDetection {
  std::string detector;
  eval::DetectionMetrics metrics;
  // Visible target-scans with at least one return on the target (the
  // simulator's exact labels): the most a detector can find, the ceiling of
  // its recall.
  int64_t target_scans_with_return = 0;
  int64_t early_scans = 0;
  int64_t early_false_positives = 0;
  std::vector<Detection> detections;
  // The static-scene map at the end of the run (zeros without one).
  detect::StaticMapStats map;
  int64_t peak_map_bytes = 0;

  // recall / (target_scans_with_return / visible target-scans); 0 without
  // a target-scan with a return.
  double recall_of_ceiling() const;
  double false_positives_per_scan() const;
};

struct FamilyTracking {
  std::string detector;
  v1::AssociationMethod association = v1::ASSOCIATION_JPDA;
  eval::MotMetrics mot;
  // Confirmed tracks of which fewer than half of the confirmed rows lie
  // within the MOT threshold of a target at that time.
  int64_t false_tracks = 0;
  int64_t confirmed_tracks = 0;
  std::vector<HoverOutcome> hovers;  // per FamilyRunOptions::hovers
};

struct FamilyRun {
  std::string name;          // the spec's
  std::string description;
  int num_scans = 0;
  double duration_s = 0.0;   // first to last scan, plus one scan period
  sim::ScenarioStats stats;
  std::vector<FamilyDetection> detection;  // per detector, in order
  std::vector<FamilyTracking> tracking;    // detector-major, then association
};

// Errors of the simulator, the detectors, the tracker and the metrics,
// prefixed with the scenario's name.
absl::StatusOr<FamilyRun> RunFamilyScenario(sim::ScenarioSpec spec, const FamilyRunOptions& options);

// Confirmed tracks (ids) of which fewer than half of the confirmed rows lie
// within `threshold_m` of a target row of the same time.
int64_t CountFalseTracks(const std::vector<TargetTruth>& truth, const std::vector<TrackEstimate>& tracks,
                         double threshold_m, int64_t* confirmed_tracks);

// The HoverOutcome of `hover` (times from `first_t_ns`): its scans are the
// target's rows of `truth` within it, its matches those of
// `correspondences` (EvaluateMot's, on the same truth).
HoverOutcome ScoreHover(const HoverInterval& hover, int64_t first_t_ns, const std::vector<TargetTruth>& truth,
                        const std::vector<eval::MotCorrespondence>& correspondences);

}  // namespace uavtrack::experiment

#endif  // UAVTRACK_EXPERIMENT_FAMILY_RUN_H_

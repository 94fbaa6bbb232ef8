// Runs detector configurations over a recorded log and scores them: the loop
// behind the detection tool, the paper's Table I and the service's
// equivalence tests, kept in one place so that they cannot drift apart.
#ifndef UAVTRACK_EVAL_DETECTOR_REPLAY_H_
#define UAVTRACK_EVAL_DETECTOR_REPLAY_H_

#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/core/detection.h"
#include "lib/detect/detector.h"
#include "lib/eval/detection_metrics.h"
#include "lib/io/scan_log.h"

namespace uavtrack::eval {

// One configuration's result over the whole log.
struct DetectorReplay {
  v1::DetectorConfig config;  // as resolved
  std::vector<Detection> detections;
  // Per detection (same order): the target it matched, or kNoTarget; all
  // kNoTarget when the log has no ground truth.
  std::vector<int64_t> matched_target;
  DetectionMetrics metrics;        // empty when the log has no ground truth
  // Scans of a log with ground truth that have no truth rows: not scored
  // (their detections are neither true nor false positives).
  int64_t unscored_scans = 0;
  detect::DetectorStats totals;    // stage counts summed over the scans
};

struct ReplayOptions {
  DetectionMatchOptions match;
  std::string sensor_id = "log";   // the scans' sensor id (a log holds one)
  // Called after each scan with (scans done, scans in all), for progress.
  std::function<void(size_t, size_t)> progress;
  // Called with (configuration index, scan index, the detector's output) for
  // every scan and configuration, e.g. to record the candidates.
  std::function<void(size_t, size_t, const detect::DetectorOutput&)> on_output;
};

// Each scan is read once and given to one Detector per configuration, in
// order. Fails on the first unreadable scan or rejected input, naming the
// scan and the configuration.
absl::StatusOr<std::vector<DetectorReplay>> ReplayDetectors(
    const io::ScanLog& log, const std::vector<v1::DetectorConfig>& configs,
    const ReplayOptions& options);

}  // namespace uavtrack::eval

#endif  // UAVTRACK_EVAL_DETECTOR_REPLAY_H_

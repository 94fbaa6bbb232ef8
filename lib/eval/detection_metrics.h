// Detection quality against ground truth (the paper's Table I): per scan,
// detections are matched one-to-one to the visible targets within a distance,
// optimally (most matches, then least total distance); matched detections are
// true positives, the rest false positives, unmatched visible targets false
// negatives. Every rate is computed from the counts it reports.
#ifndef UAVTRACK_EVAL_DETECTION_METRICS_H_
#define UAVTRACK_EVAL_DETECTION_METRICS_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/types/span.h"
#include "lib/core/detection.h"
#include "lib/core/ground_truth.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"

namespace uavtrack::eval {

struct DetectionMatchOptions {
  // A detection farther than this from every visible target is a false
  // positive. Default 2 m: the paper's GNSS ground truth is unreliable below
  // ~2 m separation, and a 1-2 point centroid on a 0.45 m airframe at 25 m is
  // off by well under that.
  double max_distance = 2.0;
  // Returns within this distance of a target's centre count as the target's
  // points in the sparsity histogram. Default 0.5 m: the half-diagonal of a
  // 450 mm quadrotor plus range noise.
  double target_radius = 0.5;
};

// A detection that matched no visible target: a false positive.
inline constexpr int64_t kNoTarget = -1;

struct DetectionMetrics {
  int64_t frames = 0;           // scans scored
  int64_t visible_frames = 0;   // scans with at least one visible target
  int64_t detected_frames = 0;  // visible frames with at least one true positive
  int64_t visible_targets = 0;  // target-scans with the target visible
  int64_t tp = 0, fp = 0, fn = 0;
  double sum_squared_error = 0.0;  // over true positives, m^2
  // Returns on a visible target per scan -> number of target-scans.
  std::map<int, int64_t> returns_histogram;

  // Rates; 0 when their denominator is 0.
  double precision() const;
  double recall() const;
  double f1() const;
  // Det% / 100: detected_frames / visible_frames. "Frames with a
  // detection" counts only detections of a visible target: a scan whose only
  // detection is clutter has not detected the target.
  double detection_rate() const;
  double rmse() const;            // sqrt(sum_squared_error / tp)
};

// Accumulates DetectionMetrics scan by scan.
class DetectionEvaluator {
 public:
  explicit DetectionEvaluator(DetectionMatchOptions options = {}) : options_(options) {}

  // Scores one scan. `truth` holds the scan's ground-truth rows (invisible
  // targets are ignored); detections are compared in the global frame.
  // Returns, per detection, the id of the target it matched or kNoTarget.
  std::vector<int64_t> AddFrame(absl::Span<const TargetTruth> truth,
                                absl::Span<const Detection> detections);

  // Adds the returns on each visible target of a scan to the histogram.
  void AddTargetReturns(const Scan& scan, const Pose& pose, absl::Span<const TargetTruth> truth);

  const DetectionMetrics& metrics() const { return metrics_; }
  const DetectionMatchOptions& options() const { return options_; }

 private:
  DetectionMatchOptions options_;
  DetectionMetrics metrics_;
};

// Points of `scan` (sensor frame) within `radius` of `target_global`.
int CountReturnsNear(const Scan& scan, const Pose& pose, const Eigen::Vector3d& target_global,
                     double radius);

// The metrics as a small human-readable report: the counts, the rates
// computed from them, and the returns-per-target histogram.
std::string FormatDetectionReport(const DetectionMetrics& m);

}  // namespace uavtrack::eval

#endif  // UAVTRACK_EVAL_DETECTION_METRICS_H_

#include "lib/eval/detection_metrics.h"

#include <cmath>
#include <limits>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/assign/linear_assignment.h"

namespace uavtrack::eval {
namespace {

double Ratio(double num, double den) { return den > 0 ? num / den : 0.0; }

}  // namespace

double DetectionMetrics::precision() const { return Ratio(tp, tp + fp); }
double DetectionMetrics::recall() const { return Ratio(tp, tp + fn); }
double DetectionMetrics::f1() const { return Ratio(2.0 * tp, 2.0 * tp + fp + fn); }
double DetectionMetrics::detection_rate() const { return Ratio(detected_frames, visible_frames); }
double DetectionMetrics::rmse() const { return std::sqrt(Ratio(sum_squared_error, tp)); }

std::vector<int64_t> DetectionEvaluator::AddFrame(absl::Span<const TargetTruth> truth,
                                                  absl::Span<const Detection> detections) {
  std::vector<const TargetTruth*> visible;
  for (const TargetTruth& t : truth) {
    if (t.visible) visible.push_back(&t);
  }
  Eigen::MatrixXd cost(visible.size(), detections.size());
  for (size_t i = 0; i < visible.size(); ++i) {
    for (size_t j = 0; j < detections.size(); ++j) {
      const double d = (detections[j].position_global - visible[i]->position).norm();
      cost(i, j) = d <= options_.max_distance ? d : std::numeric_limits<double>::infinity();
    }
  }
  const assign::Assignment match = assign::SolveAssignment(cost);

  DetectionMetrics& m = metrics_;
  ++m.frames;
  m.visible_targets += static_cast<int64_t>(visible.size());
  m.tp += match.pairs;
  m.fp += static_cast<int64_t>(detections.size()) - match.pairs;
  m.fn += static_cast<int64_t>(visible.size()) - match.pairs;
  std::vector<int64_t> target_of_detection(detections.size(), kNoTarget);
  for (size_t i = 0; i < visible.size(); ++i) {
    const int j = match.col_of_row[i];
    if (j == assign::kUnassigned) continue;
    m.sum_squared_error += cost(i, j) * cost(i, j);
    target_of_detection[j] = visible[i]->target_id;
  }
  if (!visible.empty()) {
    ++m.visible_frames;
    if (match.pairs > 0) ++m.detected_frames;
  }
  return target_of_detection;
}

void DetectionEvaluator::AddTargetReturns(const Scan& scan, const Pose& pose,
                                          absl::Span<const TargetTruth> truth) {
  for (const TargetTruth& t : truth) {
    if (!t.visible) continue;
    ++metrics_.returns_histogram[CountReturnsNear(scan, pose, t.position, options_.target_radius)];
  }
}

int CountReturnsNear(const Scan& scan, const Pose& pose, const Eigen::Vector3d& target_global,
                     double radius) {
  // Compare in the sensor frame: one transform instead of one per point.
  const Eigen::Vector3d target = pose.orientation.inverse() * (target_global - pose.position);
  const double r2 = radius * radius;
  int count = 0;
  for (const LidarPoint& p : scan.points) {
    if ((Eigen::Vector3d(p.x, p.y, p.z) - target).squaredNorm() <= r2) ++count;
  }
  return count;
}

std::string FormatDetectionReport(const DetectionMetrics& m) {
  std::string out;
  absl::StrAppendFormat(&out, "scans %d, with a visible target %d, visible target-scans %d\n", m.frames,
                        m.visible_frames, m.visible_targets);
  absl::StrAppendFormat(&out, "TP %d  FP %d  FN %d\n", m.tp, m.fp, m.fn);
  absl::StrAppendFormat(&out, "precision %.3f = TP/(TP+FP)   recall %.3f = TP/(TP+FN)   F1 %.3f\n",
                        m.precision(), m.recall(), m.f1());
  absl::StrAppendFormat(&out, "Det%% %.1f = %d detected of %d visible scans   RMSE %.3f m over %d TP\n",
                        100.0 * m.detection_rate(), m.detected_frames, m.visible_frames, m.rmse(), m.tp);
  if (!m.returns_histogram.empty()) {
    int64_t total = 0;
    for (const auto& [returns, count] : m.returns_histogram) total += count;
    absl::StrAppend(&out, "returns on a visible target per scan:");
    for (const auto& [returns, count] : m.returns_histogram) {
      absl::StrAppendFormat(&out, "  %d: %d (%.1f%%)", returns, count, 100.0 * count / total);
    }
    absl::StrAppend(&out, "\n");
  }
  return out;
}

}  // namespace uavtrack::eval

#include "lib/eval/detector_replay.h"

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"

namespace uavtrack::eval {

absl::StatusOr<std::vector<DetectorReplay>> ReplayDetectors(
    const io::ScanLog& log, const std::vector<v1::DetectorConfig>& configs,
    const ReplayOptions& options) {
  std::vector<detect::Detector> detectors;
  std::vector<DetectionEvaluator> evaluators;
  std::vector<DetectorReplay> results(configs.size());
  for (size_t c = 0; c < configs.size(); ++c) {
    UAVTRACK_ASSIGN_OR_RETURN(detect::Detector d, detect::Detector::Create(configs[c]));
    results[c].config = d.config();
    detectors.push_back(std::move(d));
    evaluators.emplace_back(options.match);
  }
  // The sparsity histogram depends on the log only; it is counted once and
  // copied into every result.
  DetectionEvaluator returns(options.match);
  for (size_t i = 0; i < log.size(); ++i) {
    UAVTRACK_ASSIGN_OR_RETURN(Scan scan, log.ReadScan(i));
    scan.sensor_id = options.sensor_id;
    const Pose& pose = log.PoseAt(i);
    const auto truth = log.TruthAt(i);
    returns.AddTargetReturns(scan, pose, truth);
    for (size_t c = 0; c < configs.size(); ++c) {
      absl::StatusOr<detect::DetectorOutput> out = detectors[c].Process(scan, pose);
      if (!out.ok()) {
        return absl::Status(out.status().code(),
                            absl::StrCat(log.path(), ": scan ", i, " (t_ns ", log.TimeNs(i),
                                         "), preset '", results[c].config.preset(),
                                         "': ", out.status().message()));
      }
      if (options.on_output) options.on_output(c, i, *out);
      DetectorReplay& r = results[c];
      r.totals += out->stats;
      std::vector<int64_t> matched(out->detections.size(), kNoTarget);
      if (log.has_ground_truth() && !truth.empty()) {
        matched = evaluators[c].AddFrame(truth, out->detections);
      } else if (log.has_ground_truth()) {
        ++r.unscored_scans;
      }
      r.matched_target.insert(r.matched_target.end(), matched.begin(), matched.end());
      r.detections.insert(r.detections.end(), out->detections.begin(), out->detections.end());
    }
    if (options.progress) options.progress(i + 1, log.size());
  }
  for (size_t c = 0; c < configs.size(); ++c) {
    results[c].metrics = evaluators[c].metrics();
    results[c].metrics.returns_histogram = returns.metrics().returns_histogram;
  }
  return results;
}

}  // namespace uavtrack::eval

#include "lib/experiment/family_run.h"

#include <algorithm>
#include <set>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/core/status_prefix.h"
#include "lib/detect/detector.h"
#include "lib/eval/tracker_replay.h"

namespace uavtrack::experiment {
namespace {

// The detectors of a run with their scorers, fed one frame at a time.
struct LiveDetector {
  detect::Detector detector;
  eval::DetectionEvaluator evaluator;
  FamilyDetection result;
};

absl::Status DetectFrame(const sim::SimFrame& frame, int64_t first_t_ns, double early_s,
                         std::vector<LiveDetector>& live) {
  const bool early = static_cast<double>(frame.scan.t_ns - first_t_ns) * 1e-9 < early_s;
  int64_t with_return = 0;
  for (size_t i = 0; i < frame.truth.size(); ++i) {
    with_return += frame.truth[i].visible && frame.returns_per_target[i] > 0;
  }
  for (LiveDetector& d : live) {
    UAVTRACK_ASSIGN_OR_RETURN(detect::DetectorOutput out, d.detector.Process(frame.scan, frame.sensor_pose));
    const std::vector<int64_t> matched = d.evaluator.AddFrame(frame.truth, out.detections);
    d.evaluator.AddTargetReturns(frame.scan, frame.sensor_pose, frame.truth);
    d.result.target_scans_with_return += with_return;
    if (early) {
      ++d.result.early_scans;
      d.result.early_false_positives += std::count(matched.begin(), matched.end(), eval::kNoTarget);
    }
    if (const detect::StaticSceneMap* map = d.detector.static_map(); map != nullptr) {
      d.result.map = map->stats();
      d.result.peak_map_bytes = std::max(d.result.peak_map_bytes, d.result.map.bytes);
    }
    d.result.detections.insert(d.result.detections.end(), out.detections.begin(), out.detections.end());
  }
  return absl::OkStatus();
}

absl::Status SimulateAndDetect(sim::ScenarioSpec spec, const FamilyRunOptions& options, FamilyRun& run,
                               std::vector<int64_t>& scan_times, std::vector<TargetTruth>& truth) {
  UAVTRACK_ASSIGN_OR_RETURN(sim::Scenario scenario, sim::Scenario::Create(std::move(spec), options.noise_seed));
  std::vector<LiveDetector> live;
  for (const NamedDetector& named : options.detectors) {
    UAVTRACK_ASSIGN_OR_RETURN(detect::Detector detector, detect::Detector::Create(named.config));
    live.push_back(LiveDetector{std::move(detector), eval::DetectionEvaluator(options.match), {}});
    live.back().result.detector = named.name;
  }
  for (int k = 0; k < scenario.num_scans(); ++k) {
    UAVTRACK_ASSIGN_OR_RETURN(const sim::SimFrame frame, scenario.Next());
    run.stats.Add(frame);
    scan_times.push_back(frame.scan.t_ns);
    truth.insert(truth.end(), frame.truth.begin(), frame.truth.end());
    UAVTRACK_RETURN_IF_ERROR(DetectFrame(frame, scan_times.front(), options.early_s, live));
  }
  for (LiveDetector& d : live) {
    d.result.metrics = d.evaluator.metrics();
    run.detection.push_back(std::move(d.result));
  }
  return absl::OkStatus();
}

absl::Status Track(const FamilyRunOptions& options, const std::vector<int64_t>& scan_times,
                   const std::vector<TargetTruth>& truth, FamilyRun& run) {
  for (const FamilyDetection& detection : run.detection) {
    for (const v1::AssociationMethod method : options.associations) {
      FamilyTracking tracking;
      tracking.detector = detection.detector;
      tracking.association = method;
      v1::TrackerConfig config = options.tracker;
      config.set_association(method);
      UAVTRACK_ASSIGN_OR_RETURN(const eval::TrackerReplay replay,
                                eval::ReplayTracker(scan_times, detection.detections, config));
      std::vector<eval::MotCorrespondence> correspondences;
      UAVTRACK_ASSIGN_OR_RETURN(tracking.mot, eval::EvaluateMot(truth, replay.tracks, options.mot, &correspondences));
      tracking.false_tracks =
          CountFalseTracks(truth, replay.tracks, options.mot.threshold_m, &tracking.confirmed_tracks);
      for (const HoverInterval& hover : options.hovers) {
        tracking.hovers.push_back(ScoreHover(hover, scan_times.front(), truth, correspondences));
      }
      run.tracking.push_back(std::move(tracking));
    }
  }
  return absl::OkStatus();
}

}  // namespace

double FamilyDetection::recall_of_ceiling() const {
  if (target_scans_with_return == 0 || metrics.visible_targets == 0) return 0.0;
  return static_cast<double>(metrics.tp) / static_cast<double>(target_scans_with_return);
}

double FamilyDetection::false_positives_per_scan() const {
  return metrics.frames > 0 ? static_cast<double>(metrics.fp) / static_cast<double>(metrics.frames) : 0.0;
}

int64_t CountFalseTracks(const std::vector<TargetTruth>& truth, const std::vector<TrackEstimate>& tracks,
                         double threshold_m, int64_t* confirmed_tracks) {
  absl::flat_hash_map<int64_t, std::vector<const TargetTruth*>> truth_at;
  for (const TargetTruth& t : truth) truth_at[t.t_ns].push_back(&t);
  // Per confirmed track id: (confirmed rows, rows near a target), in id order.
  std::map<int64_t, std::pair<int64_t, int64_t>> rows;
  const double threshold_sq = threshold_m * threshold_m;
  for (const TrackEstimate& e : tracks) {
    if (e.status != TrackStatus::kConfirmed) continue;
    auto& [all, near] = rows[e.track_id];
    ++all;
    const auto it = truth_at.find(e.t_ns);
    if (it == truth_at.end()) continue;
    for (const TargetTruth* t : it->second) {
      if ((t->position - e.position).squaredNorm() <= threshold_sq) {
        ++near;
        break;
      }
    }
  }
  int64_t false_tracks = 0;
  for (const auto& [id, counts] : rows) false_tracks += 2 * counts.second < counts.first;
  if (confirmed_tracks != nullptr) *confirmed_tracks = static_cast<int64_t>(rows.size());
  return false_tracks;
}

HoverOutcome ScoreHover(const HoverInterval& hover, int64_t first_t_ns, const std::vector<TargetTruth>& truth,
                        const std::vector<eval::MotCorrespondence>& correspondences) {
  HoverOutcome outcome;
  outcome.hover = hover;
  const auto during = [&](int64_t t_ns) {
    const double t_s = static_cast<double>(t_ns - first_t_ns) * 1e-9;
    return t_s >= hover.start_s && t_s < hover.start_s + hover.duration_s;
  };
  std::set<int64_t> scans;
  for (const TargetTruth& t : truth) {
    if (t.target_id == hover.target_id && during(t.t_ns)) scans.insert(t.t_ns);
  }
  std::set<int64_t> ids;
  std::set<int64_t> covered;
  for (const eval::MotCorrespondence& c : correspondences) {
    if (c.target_id != hover.target_id || scans.count(c.t_ns) == 0) continue;
    ids.insert(c.track_id);
    covered.insert(c.t_ns);
  }
  outcome.track_ids = static_cast<int>(ids.size());
  outcome.covered = scans.empty() ? 0.0 : static_cast<double>(covered.size()) / scans.size();
  return outcome;
}

absl::StatusOr<FamilyRun> RunFamilyScenario(sim::ScenarioSpec spec, const FamilyRunOptions& options) {
  FamilyRun run;
  run.name = spec.name;
  run.description = spec.description;
  run.num_scans = spec.num_scans;
  std::vector<int64_t> scan_times;
  std::vector<TargetTruth> truth;
  if (absl::Status s = SimulateAndDetect(std::move(spec), options, run, scan_times, truth); !s.ok()) {
    return WithPrefix(run.name, s);
  }
  if (scan_times.size() >= 2) {
    run.duration_s = static_cast<double>(scan_times.back() - scan_times.front()) * 1e-9 +
                     static_cast<double>(scan_times[1] - scan_times[0]) * 1e-9;
  }
  if (absl::Status s = Track(options, scan_times, truth, run); !s.ok()) return WithPrefix(run.name, s);
  return run;
}

}  // namespace uavtrack::experiment

// uavtrack_track: runs the detector and the multi-UAV tracker over a
// recorded log (or the tracker over a detections CSV of that log), writes
// the tracks CSV and, when the log has ground truth, prints the MOT metrics;
// --mcap records the run (points, detections, tracks, poses) for Foxglove
// Studio.
#include <cmath>
#include <cstdio>
#include <string>
#include <unistd.h>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "lib/cli/command_line.h"
#include "lib/config/proto_file.h"
#include "lib/core/status_macros.h"
#include "lib/config/detector_config.h"
#include "lib/eval/detector_replay.h"
#include "lib/eval/mot_metrics.h"
#include "lib/eval/tracker_replay.h"
#include "lib/input/log_flags.h"
#include "lib/io/detection_file.h"
#include "lib/io/track_file.h"
#include "lib/viz/run_recorder.h"
#include "lib/config/tracker_config.h"

ABSL_FLAG(std::string, preset, uavtrack::config::kDefaultPreset,
          "Detector preset (see uavtrack_detect --help). Ignored with --detector_config or --detections.");
ABSL_FLAG(std::string, detector_config, "", "Detector config file (protobuf text or JSON v1::DetectorConfig).");
ABSL_FLAG(std::string, detections, "",
          "Track these detections (a CSV written by uavtrack_detect --out for this log) instead of running "
          "the detector.");
ABSL_FLAG(std::string, tracker_config, "", "Tracker config file (protobuf text or JSON v1::TrackerConfig). Empty: defaults.");
ABSL_FLAG(std::string, association, "",
          "hungarian, jpda, jipda or jipda_star: overrides the tracker config's association method. Empty: keep it.");
ABSL_FLAG(std::string, out, "", "Write every step's tracks (all statuses) to this CSV. Empty: do not write.");
ABSL_FLAG(std::string, mcap, "",
          "Write the run as an MCAP file for Foxglove Studio: each scan's points, detections, tracks "
          "(3-sigma ellipsoids, status, velocity) and ego pose (/uavtrack/points, /uavtrack/detections, "
          "/uavtrack/tracks, /tf). Empty: do not write.");
ABSL_FLAG(double, threshold_m, 2.0, "MOT metrics: a track within this distance (m) of a target matches it.");
ABSL_FLAG(bool, show_config, false, "Print the resolved tracker configuration in protobuf text format.");

namespace uavtrack {
namespace {

constexpr char kUsage[] =
    "uavtrack_track --log PATH [--preset SM | --detector_config FILE | --detections FILE]\n"
    "               [--tracker_config FILE] [--association NAME] [--out tracks.csv] [--mcap run.mcap]\n\n"
    "Tracks small UAVs through a recorded Mid-360 log: the detector, then the IMM tracker\n"
    "with Hungarian, JPDA, JIPDA or JIPDA* association and tentative/confirmed/dormant tracks. Prints\n"
    "the tracker's counters and, when the log has ground_truth.csv, the CLEAR MOT metrics of the\n"
    "confirmed tracks (MOTA, MOTP, IDSW, ...; see uavtrack_mot --help). Exit status 0 on success,\n"
    "1 on any error.";

absl::StatusOr<v1::TrackerConfig> TrackerConfigFromFlags() {
  v1::TrackerConfig config;
  if (!absl::GetFlag(FLAGS_tracker_config).empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(config, config::LoadTrackerConfig(absl::GetFlag(FLAGS_tracker_config)));
  }
  const std::string method = absl::GetFlag(FLAGS_association);
  if (method.empty()) return config;
  absl::StatusOr<v1::AssociationMethod> parsed = config::ParseAssociationMethod(method);
  if (!parsed.ok()) return absl::InvalidArgumentError(absl::StrCat("--", parsed.status().message()));
  config.set_association(*parsed);
  return config;
}

absl::StatusOr<std::vector<Detection>> DetectionsFromFlags(const io::ScanLog& log) {
  if (!absl::GetFlag(FLAGS_detections).empty()) {
    return io::ReadDetectionFile(absl::GetFlag(FLAGS_detections));
  }
  v1::DetectorConfig config;
  if (!absl::GetFlag(FLAGS_detector_config).empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(config, config::LoadDetectorConfig(absl::GetFlag(FLAGS_detector_config)));
  } else {
    UAVTRACK_ASSIGN_OR_RETURN(config, config::DetectorPreset(absl::GetFlag(FLAGS_preset)));
  }
  eval::ReplayOptions options;
  if (isatty(fileno(stderr))) {
    options.progress = [](size_t done, size_t all) {
      if (done % 50 == 0 || done == all) std::fprintf(stderr, "\r  detecting: scan %zu/%zu", done, all);
      if (done == all) std::fprintf(stderr, "\n");
    };
  }
  UAVTRACK_ASSIGN_OR_RETURN(std::vector<eval::DetectorReplay> replays,
                            eval::ReplayDetectors(log, {config}, options));
  return std::move(replays[0].detections);
}

// Each scan as a frame: its points, pose, detections and the tracks after
// its step (`detections` and `tracks` are in scan order).
absl::Status WriteMcap(const io::ScanLog& log, const std::vector<Detection>& detections,
                       const std::vector<TrackEstimate>& tracks, const std::string& path) {
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<viz::RunRecorder> recorder, viz::RunRecorder::Open(path));
  size_t next_detection = 0;
  size_t next_track = 0;
  for (size_t i = 0; i < log.size(); ++i) {
    UAVTRACK_ASSIGN_OR_RETURN(const Scan scan, log.ReadScan(i));
    UAVTRACK_RETURN_IF_ERROR(recorder->WriteScan(scan));
    PerceptionFrame frame;
    frame.t_ns = scan.t_ns;
    frame.sensor_pose = log.PoseAt(i);
    for (; next_detection < detections.size() && detections[next_detection].t_ns == frame.t_ns; ++next_detection) {
      frame.detections.push_back(detections[next_detection]);
    }
    for (; next_track < tracks.size() && tracks[next_track].t_ns == frame.t_ns; ++next_track) {
      frame.tracks.push_back(tracks[next_track]);
    }
    UAVTRACK_RETURN_IF_ERROR(recorder->WriteFrame(frame));
  }
  UAVTRACK_RETURN_IF_ERROR(recorder->Close());
  std::printf("MCAP written to %s: %zu scans, %llu messages\n", path.c_str(), log.size(),
              static_cast<unsigned long long>(recorder->counts().messages));
  return absl::OkStatus();
}

absl::Status Run() {
  if (absl::GetFlag(FLAGS_log).empty()) return absl::InvalidArgumentError("--log is required (see --help)");
  const double threshold = absl::GetFlag(FLAGS_threshold_m);
  if (!(threshold > 0.0) || !std::isfinite(threshold)) {
    return absl::InvalidArgumentError("--threshold_m: must be a finite number > 0");
  }
  UAVTRACK_ASSIGN_OR_RETURN(const v1::TrackerConfig config, TrackerConfigFromFlags());
  UAVTRACK_RETURN_IF_ERROR(config::ValidateTrackerConfig(config));
  if (absl::GetFlag(FLAGS_show_config)) std::printf("%s", config::ToText(config).c_str());
  UAVTRACK_ASSIGN_OR_RETURN(const std::unique_ptr<io::ScanLog> opened, input::OpenLogFromFlags());
  const io::ScanLog& log = *opened;
  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<Detection> detections, DetectionsFromFlags(log));

  UAVTRACK_ASSIGN_OR_RETURN(const eval::TrackerReplay replay,
                            eval::ReplayTracker(log.ScanTimes(), detections, config));
  const track::TrackerStats& s = replay.stats;
  std::printf("log %s: %zu scans, %zu detections, association %s\n", log.path().c_str(), log.size(),
              detections.size(),
              std::string(config::AssociationMethodName(config.association())).c_str());
  input::PrintLogNotes(log);
  std::printf(
      "tracker: %lld tracks started, %lld confirmed, %lld resurrected, %lld deleted; dropped %lld non-finite "
      "detections, %lld past max_tracks; %lld filter failures; JPDA approximated clusters %lld (max error bound %g)\n",
      static_cast<long long>(s.tracks_started), static_cast<long long>(s.tracks_confirmed),
      static_cast<long long>(s.resurrections), static_cast<long long>(s.tracks_deleted),
      static_cast<long long>(s.dropped_non_finite), static_cast<long long>(s.dropped_by_track_limit),
      static_cast<long long>(s.filter_failures), static_cast<long long>(s.jpda_approximated_clusters),
      s.jpda_max_error_bound);
  if (config.association() == v1::ASSOCIATION_JPDA) {
    std::printf("JPDA: %lld clusters solved with unresolved pairs, %lld with pairs too large to enumerate (as plain JPDA)\n",
                static_cast<long long>(s.jpda_unresolved_clusters),
                static_cast<long long>(s.jpda_unresolved_too_large));
  }
  if (config.association() == v1::ASSOCIATION_JIPDA_STAR) {
    std::printf("JIPDA*: %lld clusters too large to enumerate, solved as JIPDA\n",
                static_cast<long long>(s.jipda_unpruned_clusters));
  }
  if (!absl::GetFlag(FLAGS_out).empty()) {
    UAVTRACK_RETURN_IF_ERROR(io::WriteTrackFile(absl::GetFlag(FLAGS_out), replay.tracks));
    std::printf("tracks written to %s\n", absl::GetFlag(FLAGS_out).c_str());
  }
  if (!absl::GetFlag(FLAGS_mcap).empty()) {
    UAVTRACK_RETURN_IF_ERROR(WriteMcap(log, detections, replay.tracks, absl::GetFlag(FLAGS_mcap)));
  }
  if (log.has_ground_truth()) {
    eval::MotOptions options;
    options.threshold_m = threshold;
    UAVTRACK_ASSIGN_OR_RETURN(const eval::MotMetrics metrics, eval::EvaluateMot(log.AllTruth(), replay.tracks, options));
    std::printf("MOT metrics (confirmed tracks, threshold %g m):\n%s", threshold,
                eval::FormatMotMetrics(metrics).c_str());
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace uavtrack

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, uavtrack::kUsage);
  if (absl::Status s = uavtrack::Run(); !s.ok()) return uavtrack::cli::ReportError(s);
  return 0;
}

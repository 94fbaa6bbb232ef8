// uavtrack_mot: scores a tracks CSV against ground truth with the MOT
// metrics (CLEAR MOT, MT/PT/ML, IDF1, RMSE; lib/eval/mot_metrics.h) and
// prints them as "key value" lines, for a person or a script to read.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "absl/status/status.h"
#include "lib/cli/command_line.h"
#include "lib/eval/mot_metrics.h"
#include "lib/io/ground_truth_file.h"
#include "lib/io/track_file.h"

ABSL_FLAG(std::string, truth, "",
          "Ground truth CSV: a log's ground_truth.csv (t_ns,target_id,x,y,z,visible) or plain MOT truth "
          "(t_ns,target_id,x,y,z; every row visible). Required.");
ABSL_FLAG(std::string, tracks, "", "Tracks CSV (t_ns,track_id,x,y,z,vx,vy,vz,status). Required.");
ABSL_FLAG(double, threshold_m, 2.0, "A track within this distance (m) of a target may correspond to it.");
ABSL_FLAG(bool, count_tentative, false, "Score tentative tracks too (default: confirmed only).");
ABSL_FLAG(bool, count_dormant, false, "Score dormant tracks too (default: confirmed only).");
ABSL_FLAG(bool, visible_only, false,
          "Count only ground-truth rows with visible = 1 as targets (default: every row; plain truth is "
          "all visible).");

namespace uavtrack {
namespace {

constexpr char kUsage[] =
    "uavtrack_mot --truth FILE --tracks FILE [--threshold_m 2] [--count_tentative] [--count_dormant]\n"
    "             [--visible_only]\n\n"
    "Scores tracks against ground truth: frames, GT, matches, FP, FN, identity switches,\n"
    "fragmentations, MOTA (paper eq. 11), MOTP and RMSE (m), mostly tracked / partly tracked /\n"
    "mostly lost, IDTP/IDFP/IDFN and IDF1, printed one \"key value\" line each.\n"
    "Exit status 0 on success, 1 on any error.";

int Run() {
  const std::string truth_path = absl::GetFlag(FLAGS_truth);
  const std::string tracks_path = absl::GetFlag(FLAGS_tracks);
  if (truth_path.empty()) return cli::ReportError(absl::InvalidArgumentError("--truth is required (see --help)"));
  if (tracks_path.empty()) return cli::ReportError(absl::InvalidArgumentError("--tracks is required (see --help)"));
  eval::MotOptions options;
  options.threshold_m = absl::GetFlag(FLAGS_threshold_m);
  options.count_tentative = absl::GetFlag(FLAGS_count_tentative);
  options.count_dormant = absl::GetFlag(FLAGS_count_dormant);
  options.count_invisible_truth = !absl::GetFlag(FLAGS_visible_only);
  // Checked here too, so that the message names the flag, not the option.
  if (!std::isfinite(options.threshold_m) || !(options.threshold_m > 0.0)) {
    return cli::ReportError(absl::InvalidArgumentError(
        absl::StrCat("--threshold_m = ", options.threshold_m, ": must be a finite number > 0")));
  }
  // The readers' errors already name the file (and line).
  absl::StatusOr<std::vector<TargetTruth>> truth = io::ReadGroundTruthFile(truth_path);
  if (!truth.ok()) return cli::ReportError(truth.status());
  absl::StatusOr<std::vector<TrackEstimate>> tracks = io::ReadTrackFile(tracks_path);
  if (!tracks.ok()) return cli::ReportError(tracks.status());
  absl::StatusOr<eval::MotMetrics> metrics = eval::EvaluateMot(*truth, *tracks, options);
  if (!metrics.ok()) return cli::ReportError(metrics.status());
  std::fputs(eval::FormatMotMetrics(*metrics).c_str(), stdout);
  return 0;
}

}  // namespace
}  // namespace uavtrack

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, uavtrack::kUsage);
  return uavtrack::Run();
}

// uavtrack_detect: runs the sparse-LiDAR UAV detector over a recorded log,
// prints the detections and, when the log has ground truth, the detection
// metrics. Several presets in one run print the paper's Table I layout.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <unistd.h>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "lib/cli/command_line.h"
#include "lib/config/proto_file.h"
#include "lib/core/status_macros.h"
#include "lib/config/detector_config.h"
#include "lib/eval/detector_replay.h"
#include "lib/input/log_flags.h"
#include "lib/io/detection_file.h"
#include "lib/io/text_file.h"

ABSL_FLAG(std::string, preset, uavtrack::config::kDefaultPreset,
          "Comma-separated detector presets: SM, SM_L3 (single returns against a learned static-scene model; "
          "SM is the default), O,A,B,C,D,S1,S4,MR (the paper's Table I), A_s,B_s,C_s (Table II), or 'table1' "
          "for all eight of Table I. Ignored when --config is given.");
ABSL_FLAG(std::string, config, "",
          "Detector config file (protobuf text or JSON v1::DetectorConfig; may name a preset to start from).");
ABSL_FLAG(std::string, out, "",
          "Write each configuration's detections to this CSV (with several presets: one file per "
          "preset, the preset name inserted before .csv). Empty: do not write.");
ABSL_FLAG(int, print, 20, "Print at most this many detections per configuration (-1: all).");
ABSL_FLAG(double, match_distance, 2.0, "Metrics: a detection within this distance (m) of a visible target matches it.");
ABSL_FLAG(double, target_radius, 0.5, "Metrics: returns within this distance (m) of a target count as its points.");
ABSL_FLAG(std::string, sensor_id, "log", "Sensor id given to the log's scans and detections.");
ABSL_FLAG(std::string, candidates, "",
          "Write every cluster of every scan with its verdict (accepted, or the layer that rejected it) "
          "to this CSV: config,t_ns,x,y,z,points,extent_max,range,verdict. Empty: do not write.");
ABSL_FLAG(bool, show_config, false, "Print each resolved configuration in protobuf text format.");

namespace uavtrack {
namespace {

constexpr char kUsage[] =
    "uavtrack_detect --log PATH [--preset SM | --config FILE] [--out detections.csv]\n\n"
    "Detects small UAVs in a recorded Mid-360 log (ROI, by default a static-scene model learned\n"
    "online, voxel grid, range-adaptive DBSCAN, the validation layers) and prints the detections\n"
    "and, when the log has ground_truth.csv, TP/FP/FN, precision, recall, F1, Det%, RMSE and\n"
    "the points-per-target histogram. Exit status 0 on success, 1 on any error.";

absl::StatusOr<std::vector<v1::DetectorConfig>> Configs() {
  if (!absl::GetFlag(FLAGS_config).empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(auto c, config::LoadDetectorConfig(absl::GetFlag(FLAGS_config)));
    return std::vector<v1::DetectorConfig>{c};
  }
  std::vector<std::string> names = absl::StrSplit(absl::GetFlag(FLAGS_preset), ',', absl::SkipEmpty());
  if (names.size() == 1 && names[0] == "table1") names = {"O", "A", "B", "C", "D", "S1", "S4", "MR"};
  std::vector<v1::DetectorConfig> configs;
  for (const std::string& name : names) {
    UAVTRACK_ASSIGN_OR_RETURN(auto c, config::DetectorPreset(name));
    configs.push_back(c);
  }
  if (configs.empty()) return absl::InvalidArgumentError("--preset: no preset named");
  return configs;
}

std::string OutPath(const std::string& out, const std::string& preset, bool several) {
  if (!several) return out;
  std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + "_" + preset + p.extension().string())).string();
}

const char* VerdictName(detect::Verdict v) {
  switch (v) {
    case detect::Verdict::kAccepted: return "accepted";
    case detect::Verdict::kWarmup: return "warmup";
    case detect::Verdict::kGeometry: return "layer1_geometry";
    case detect::Verdict::kClearance: return "layer1_clearance";
    case detect::Verdict::kGrounded: return "layer1_grounded";
    case detect::Verdict::kSupported: return "layer1_supported";
    case detect::Verdict::kHidden: return "layer1_hidden";
    case detect::Verdict::kJump: return "layer2_jump";
    case detect::Verdict::kConsistency: return "layer3_consistency";
  }
  return "unknown";
}

void PrintDetections(const eval::DetectorReplay& r, bool with_truth, int limit) {
  const size_t n = r.detections.size();
  const size_t shown = limit < 0 ? n : std::min<size_t>(n, static_cast<size_t>(limit));
  std::printf("detections: %zu%s\n", n, shown < n ? absl::StrFormat(" (first %zu shown)", shown).c_str() : "");
  if (shown == 0) return;
  std::printf("  %-20s %9s %9s %9s %6s %7s%s\n", "t_ns", "x", "y", "z", "points", "range", with_truth ? "  match" : "");
  for (size_t i = 0; i < shown; ++i) {
    const Detection& d = r.detections[i];
    std::string match;
    if (with_truth) {
      match = r.matched_target[i] == eval::kNoTarget ? "  FP" : absl::StrFormat("  TP target %d", r.matched_target[i]);
    }
    std::printf("  %-20lld %9.3f %9.3f %9.3f %6d %7.2f%s\n", static_cast<long long>(d.t_ns), d.position_global.x(),
                d.position_global.y(), d.position_global.z(), d.point_count, d.range, match.c_str());
  }
}

void PrintStages(const detect::DetectorStats& s) {
  std::printf(
      "stages: %lld points in; ROI dropped %lld non-finite, %lld no-return, %lld beyond r_max, %lld self returns, %lld below "
      "h_min, kept %lld; %lld voxels; %d clusters; rejected %d by Layer 1, %d by Layer 2, %d by Layer 3; %d "
      "detections\n",
      static_cast<long long>(s.input_points), static_cast<long long>(s.roi.non_finite),
      static_cast<long long>(s.roi.no_return),
      static_cast<long long>(s.roi.beyond_range), static_cast<long long>(s.roi.self_return),
      static_cast<long long>(s.roi.below_floor), static_cast<long long>(s.roi.kept),
      static_cast<long long>(s.voxels), s.clusters, s.rejected_geometry, s.rejected_jump,
      s.rejected_consistency, s.detections);
}

void PrintTable(const std::vector<eval::DetectorReplay>& results) {
  std::printf("\n%-4s %5s %6s %5s %3s | %5s %5s %5s %6s %6s %6s %6s %7s\n", "cfg", "eps0", "minPts", "v", "L3",
              "TP", "FP", "FN", "Prec", "Rec", "F1", "Det%", "RMSE m");
  for (const auto& r : results) {
    const auto& c = r.config.clustering();
    const auto& m = r.metrics;
    std::printf("%-4s %5.2f %6d %5.2f %3s | %5lld %5lld %5lld %6.3f %6.3f %6.3f %6.1f %7.3f\n",
                r.config.preset().c_str(), c.eps0(), c.min_pts(), c.voxel_size(),
                r.config.consistency().enabled() ? "on" : "off", static_cast<long long>(m.tp),
                static_cast<long long>(m.fp), static_cast<long long>(m.fn), m.precision(), m.recall(), m.f1(),
                100.0 * m.detection_rate(), m.rmse());
  }
}

// The replay's match options from --match_distance and --target_radius.
absl::StatusOr<eval::ReplayOptions> ReplayOptionsFromFlags() {
  eval::ReplayOptions options;
  options.match.max_distance = absl::GetFlag(FLAGS_match_distance);
  options.match.target_radius = absl::GetFlag(FLAGS_target_radius);
  for (const auto& [name, value] : {std::pair{"--match_distance", options.match.max_distance},
                                    std::pair{"--target_radius", options.match.target_radius}}) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      return absl::InvalidArgumentError(absl::StrFormat("%s = %g: must be a finite number > 0", name, value));
    }
  }
  options.sensor_id = absl::GetFlag(FLAGS_sensor_id);
  return options;
}

// Appends every candidate of every scan to `csv`, one row each, for
// --candidates.
std::function<void(size_t, size_t, const detect::DetectorOutput&)> CandidateRecorder(
    const std::vector<v1::DetectorConfig>& configs, const io::ScanLog& log, std::string& csv) {
  return [&configs, &log, &csv](size_t c, size_t i, const detect::DetectorOutput& out) {
    for (const detect::Candidate& k : out.candidates) {
      absl::StrAppendFormat(&csv, "%s,%d,%.4f,%.4f,%.4f,%d,%.4f,%.3f,%s\n", configs[c].preset(), log.TimeNs(i),
                            k.position_global.x(), k.position_global.y(), k.position_global.z(), k.shape.count,
                            k.shape.extent.maxCoeff(), k.shape.centroid.norm(), VerdictName(k.verdict));
    }
  };
}

// Each configuration's detections, stage counts and metrics, and its
// detections file with --out.
absl::Status ReportResults(const std::vector<eval::DetectorReplay>& results, const io::ScanLog& log) {
  const bool several = results.size() > 1;
  for (const eval::DetectorReplay& r : results) {
    std::printf("\n== preset %s ==\n", r.config.preset().empty() ? "(none)" : r.config.preset().c_str());
    if (absl::GetFlag(FLAGS_show_config)) std::printf("%s", config::ToText(r.config).c_str());
    PrintDetections(r, log.has_ground_truth(), absl::GetFlag(FLAGS_print));
    PrintStages(r.totals);
    if (log.has_ground_truth()) std::printf("%s", eval::FormatDetectionReport(r.metrics).c_str());
    if (r.unscored_scans > 0) {
      std::printf("%lld scans have no ground-truth rows and were not scored\n",
                  static_cast<long long>(r.unscored_scans));
    }
    if (!absl::GetFlag(FLAGS_out).empty()) {
      const std::string path = OutPath(absl::GetFlag(FLAGS_out), r.config.preset(), several);
      UAVTRACK_RETURN_IF_ERROR(io::WriteDetectionFile(path, r.detections));
      std::printf("detections written to %s\n", path.c_str());
    }
  }
  if (several && log.has_ground_truth()) PrintTable(results);
  return absl::OkStatus();
}

absl::Status Run() {
  const std::string log_dir = absl::GetFlag(FLAGS_log);
  if (log_dir.empty()) return absl::InvalidArgumentError("--log is required (see --help)");
  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<v1::DetectorConfig> configs, Configs());
  UAVTRACK_ASSIGN_OR_RETURN(eval::ReplayOptions options, ReplayOptionsFromFlags());
  UAVTRACK_ASSIGN_OR_RETURN(const std::unique_ptr<io::ScanLog> opened, input::OpenLogFromFlags());
  const io::ScanLog& log = *opened;
  std::printf("log %s: %zu scans, ground truth: %s\n", log_dir.c_str(), log.size(),
              log.has_ground_truth() ? "yes" : "no");
  input::PrintLogNotes(log);

  if (isatty(fileno(stderr))) {
    options.progress = [](size_t done, size_t all) {
      if (done % 50 == 0 || done == all) std::fprintf(stderr, "\r  scan %zu/%zu", done, all);
      if (done == all) std::fprintf(stderr, "\n");
    };
  }
  std::string candidates_csv = "config,t_ns,x,y,z,points,extent_max,range,verdict\n";
  const std::string candidates_path = absl::GetFlag(FLAGS_candidates);
  if (!candidates_path.empty()) options.on_output = CandidateRecorder(configs, log, candidates_csv);
  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<eval::DetectorReplay> results,
                            eval::ReplayDetectors(log, configs, options));
  if (!candidates_path.empty()) {
    UAVTRACK_RETURN_IF_ERROR(io::WriteTextFileAtomically(candidates_path, candidates_csv));
  }
  return ReportResults(results, log);
}

}  // namespace
}  // namespace uavtrack

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, uavtrack::kUsage);
  if (absl::Status s = uavtrack::Run(); !s.ok()) return uavtrack::cli::ReportError(s);
  return 0;
}

// uavtrack_experiment: the paper's experiments in one command. Simulates the
// flight and the four tracking scenarios into recorded logs, runs Table I's
// detectors and the minPts sweep on the flight, runs A_s, B_s, C_s x
// {Hungarian, JPDA} on each tracking scenario, and writes the tables, the XY
// plots and a markdown report beside the paper's figures.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/synchronization/mutex.h"
#include "lib/cli/command_line.h"
#include "lib/core/status_macros.h"
#include "lib/config/detector_config.h"
#include "lib/experiment/family_experiment.h"
#include "lib/experiment/family_report.h"
#include "lib/experiment/paper_reference.h"
#include "lib/experiment/paper_report.h"
#include "lib/experiment/scenario_run.h"
#include "lib/io/detection_file.h"
#include "lib/io/text_file.h"
#include "lib/io/track_file.h"
#include "lib/report/track_plot.h"
#include "lib/report/xy_plot_svg.h"
#include "lib/sim/scenario_presets.h"
#include "lib/config/tracker_config.h"

ABSL_FLAG(std::string, out, "results/paper",
          "Results directory: report.md, table1.csv, table3.csv, figures/, logs/, detections/, tracks/. Logs "
          "already there are replaced.");
ABSL_FLAG(bool, quick, false,
          "Quick mode for tests and smoke runs: the first 150 scans of every scenario (numbers not comparable "
          "with the paper's).");
ABSL_FLAG(int, scans, 0, "Scans per scenario (a prefix of each); 0: the presets' own lengths (or 150 with --quick).");
ABSL_FLAG(uint64_t, seed, 1, "Seed of the sensor noise of every scenario.");
ABSL_FLAG(int, jobs, 0, "Scenarios run in parallel; 0: one per hardware thread.");
ABSL_FLAG(std::string, mocap_dir, UAVTRACK_SOURCE_DIR "/data/mocap",
          "Directory of the recorded flights the scenarios replay.");
ABSL_FLAG(bool, families, true,
          "Also run the scenario families (urban, park, patrol, mast) over the tuning and report seeds with "
          "--family_presets, and write families.md and families.csv.");
ABSL_FLAG(std::string, family_tuning_seeds, "1-15",
          "Seeds the sparse-regime defaults were tuned on: a list of seeds and ranges, e.g. 1-5 or 1,3,7-9.");
ABSL_FLAG(std::string, family_report_seeds, "101-125",
          "Seeds the families are reported on, never used for tuning (same syntax); with --quick: 101,102.");
ABSL_FLAG(std::string, family_presets, "SM,SM_L3,S1,MR,B_s",
          "Detector presets run on the families, the sparse-regime ones beside the paper's.");
ABSL_FLAG(std::string, associations, "hungarian,jpda,jipda,jipda_star",
          "Association methods every tracking run is repeated with (the flight, the tracking scenarios, the "
          "families): the paper's two (M of N) beside JIPDA and JIPDA* (existence). Table III shows the first "
          "two; the comparison section and families.md all of them.");
ABSL_FLAG(std::string, tracker_config, "",
          "Tracker config file (protobuf text or JSON v1::TrackerConfig) for every tracking run; its association "
          "method is overridden per run. Empty: defaults.");

namespace uavtrack {
namespace {

constexpr char kUsage[] =
    "uavtrack_experiment [--out results/paper] [--quick] [--seed N] [--jobs N]\n\n"
    "Regenerates the paper's Table I (eight detector configurations on the simulated flight, plus a\n"
    "minPts sweep) and Table III (A_s, B_s, C_s x Hungarian, JPDA x four two-UAV scenarios: MOTA,\n"
    "RMSE, IDSW, MOTP, IDF1, aggregates), an XY plot per scenario and association (SVG), and\n"
    "report.md setting every figure beside the paper's. Then (--families) the scenario families of the\n"
    "sparse regime over the tuning and report seeds with the sparse-regime presets beside the paper's:\n"
    "families.md (precision, recall against the ceiling, false detections, MOTA, IDF1, identity\n"
    "switches, false tracks, the bars) and families.csv (every scenario's numbers). Prints a progress\n"
    "line and the tables. Exit status 0 on success, 1 on any error.";

constexpr int kQuickScans = 150;
constexpr char kQuickReportSeeds[] = "101,102";
constexpr char kQuickTuningSeeds[] = "1";

// "1-5,9" -> 1 2 3 4 5 9.
absl::StatusOr<std::vector<uint64_t>> ParseSeeds(const std::string& flag, const std::string& text) {
  std::vector<uint64_t> seeds;
  for (absl::string_view part : absl::StrSplit(text, ',', absl::SkipEmpty())) {
    const std::vector<std::string> ends = absl::StrSplit(part, '-');
    uint64_t lo = 0, hi = 0;
    if (ends.size() > 2 || !absl::SimpleAtoi(ends[0], &lo) || !absl::SimpleAtoi(ends.back(), &hi) || hi < lo ||
        hi - lo > 100000) {
      return absl::InvalidArgumentError(absl::StrCat("--", flag, ": \"", part, "\" is no seed or range of seeds"));
    }
    for (uint64_t seed = lo; seed <= hi; ++seed) seeds.push_back(seed);
  }
  return seeds;
}

// One progress slot per scenario, printed together on one line.
class Progress {
 public:
  explicit Progress(std::vector<std::string> names)
      : names_(std::move(names)), state_(names_.size(), "waiting"), tty_(isatty(fileno(stderr))) {}

  void Update(size_t slot, const std::string& phase, size_t done, size_t total) {
    const int percent = total ? static_cast<int>(100 * done / total) : 100;
    absl::MutexLock lock(&mutex_);
    std::string state = absl::StrFormat("%s %d%%", phase, percent);
    // Without a terminal, one line per phase completed; with one, a line
    // redrawn every 10 %.
    const bool finished = done == total;
    if (state == state_[slot] || (!finished && percent % 10 != 0)) return;
    // Without a terminal, only completed phases are shown, of every slot.
    if (!tty_ && !finished) return;
    state_[slot] = state;
    std::vector<std::string> parts;
    for (size_t i = 0; i < names_.size(); ++i) parts.push_back(absl::StrCat(names_[i], " ", state_[i]));
    std::fprintf(stderr, "%s[%4.0f s] %s%s", tty_ ? "\r" : "", Seconds(), absl::StrJoin(parts, " | ").c_str(),
                 tty_ ? "   " : "\n");
  }

  void Done() {
    if (tty_) std::fprintf(stderr, "\n");
  }

  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  const std::vector<std::string> names_;
  absl::Mutex mutex_;  // one line at a time on stderr
  std::vector<std::string> state_ ABSL_GUARDED_BY(mutex_);
  const bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

absl::StatusOr<std::vector<v1::AssociationMethod>> AssociationsFromFlags() {
  std::vector<v1::AssociationMethod> methods;
  for (absl::string_view name : absl::StrSplit(absl::GetFlag(FLAGS_associations), ',', absl::SkipEmpty())) {
    absl::StatusOr<v1::AssociationMethod> method = config::ParseAssociationMethod(name);
    if (!method.ok()) return absl::InvalidArgumentError(absl::StrCat("--associations: ", method.status().message()));
    methods.push_back(*method);
  }
  for (v1::AssociationMethod paper : {v1::ASSOCIATION_HUNGARIAN, v1::ASSOCIATION_JPDA}) {
    if (std::find(methods.begin(), methods.end(), paper) == methods.end()) {
      return absl::InvalidArgumentError("--associations: must include hungarian and jpda (Table III)");
    }
  }
  return methods;
}

absl::StatusOr<v1::TrackerConfig> TrackerConfigFromFlags() {
  if (absl::GetFlag(FLAGS_tracker_config).empty()) return v1::TrackerConfig();
  return config::LoadTrackerConfig(absl::GetFlag(FLAGS_tracker_config));
}

std::string SafeName(const std::string& name) {
  std::string out = name;
  std::replace(out.begin(), out.end(), ' ', '_');
  return out;
}

// The detections and tracks of a run, for uavtrack_mot and uavtrack_track.
absl::Status WriteRunFiles(const std::string& out, const experiment::ScenarioRun& run) {
  for (size_t d = 0; d < run.detection.size(); ++d) {
    const std::string dir = absl::StrCat(out, "/detections/", run.name);
    UAVTRACK_RETURN_IF_ERROR(io::CreateDirectories(dir));
    UAVTRACK_RETURN_IF_ERROR(io::WriteDetectionFile(absl::StrCat(dir, "/", SafeName(run.detector_names[d]), ".csv"),
                                                    run.detection[d].detections));
  }
  for (const experiment::TrackingRun& t : run.tracking) {
    const std::string dir = absl::StrCat(out, "/tracks/", run.name);
    UAVTRACK_RETURN_IF_ERROR(io::CreateDirectories(dir));
    UAVTRACK_RETURN_IF_ERROR(io::WriteTrackFile(
        absl::StrCat(dir, "/", SafeName(t.detector), "_", config::AssociationMethodName(t.association), ".csv"),
        t.replay.tracks));
  }
  return absl::OkStatus();
}

// The XY plots of a tracking scenario for the first detector, one per
// association; paths relative to `out`.
absl::StatusOr<std::vector<std::string>> WriteFigures(const std::string& out, const experiment::ScenarioRun& run) {
  std::vector<std::string> files;
  if (run.tracking.empty()) return files;
  const std::string& detector = run.tracking.front().detector;
  UAVTRACK_RETURN_IF_ERROR(io::CreateDirectories(out + "/figures"));
  for (const experiment::TrackingRun& t : run.tracking) {
    if (t.detector != detector) continue;
    const std::string association(config::AssociationMethodName(t.association));
    const report::XyPlot plot = report::MakeTrackPlot(
        absl::StrCat(run.name, ": ", detector, " + ", association, " (truth dashed, tracks solid)"), run.truth,
        t.replay.tracks, {report::SensorPoses{"", run.sensor_poses}});
    UAVTRACK_ASSIGN_OR_RETURN(const std::string svg, report::RenderXyPlotSvg(plot));
    const std::string file = absl::StrCat("figures/", run.name, "_", association, ".svg");
    UAVTRACK_RETURN_IF_ERROR(io::WriteTextFileAtomically(absl::StrCat(out, "/", file), svg));
    files.push_back(file);
  }
  return files;
}

std::string TableICsv(const experiment::ScenarioRun& flight) {
  std::string csv = "config,tp,fp,fn,precision,recall,f1,detection_percent,rmse_m\n";
  for (size_t i = 0; i < flight.detection.size(); ++i) {
    const eval::DetectionMetrics& m = flight.detection[i].metrics;
    absl::StrAppendFormat(&csv, "%s,%d,%d,%d,%.6f,%.6f,%.6f,%.4f,%.6f\n", flight.detector_names[i], m.tp, m.fp, m.fn,
                          m.precision(), m.recall(), m.f1(), 100.0 * m.detection_rate(), m.rmse());
  }
  return csv;
}

std::string TableIIICsv(const std::vector<experiment::ScenarioRun>& runs) {
  std::string csv = "scenario,detector,association,mota,rmse_m,id_switches,motp_m,idf1,matches,gt,false_positives,"
                    "misses,fragmentations\n";
  for (const experiment::ScenarioRun& run : runs) {
    for (const experiment::TrackingRun& t : run.tracking) {
      const eval::MotMetrics& m = t.mot;
      absl::StrAppendFormat(&csv, "%s,%s,%s,%.6f,%.6f,%d,%.6f,%.6f,%d,%d,%d,%d,%d\n", run.name, t.detector,
                            config::AssociationMethodName(t.association), m.mota, m.rmse_m, m.id_switches, m.motp_m,
                            m.idf1, m.matches, m.gt, m.false_positives, m.misses, m.fragmentations);
    }
  }
  return csv;
}

absl::StatusOr<std::vector<experiment::NamedDetector>> FamilyDetectors() {
  std::vector<experiment::NamedDetector> detectors;
  for (absl::string_view name : absl::StrSplit(absl::GetFlag(FLAGS_family_presets), ',', absl::SkipEmpty())) {
    absl::StatusOr<v1::DetectorConfig> config = config::DetectorPreset(name);
    if (!config.ok()) return absl::InvalidArgumentError(absl::StrCat("--family_presets: ", config.status().message()));
    detectors.push_back({std::string(name), *std::move(config)});
  }
  if (detectors.empty()) return absl::InvalidArgumentError("--family_presets: no preset named");
  return detectors;
}

// The families' part: families.md and families.csv.
absl::Status RunFamilies(const std::string& out, const std::string& command, bool quick, int scans, int jobs,
                         const v1::TrackerConfig& tracker) {
  experiment::FamilyExperimentOptions options;
  UAVTRACK_ASSIGN_OR_RETURN(options.tuning_seeds,
                            ParseSeeds("family_tuning_seeds", quick ? kQuickTuningSeeds
                                                                    : absl::GetFlag(FLAGS_family_tuning_seeds)));
  UAVTRACK_ASSIGN_OR_RETURN(options.report_seeds,
                            ParseSeeds("family_report_seeds", quick ? kQuickReportSeeds
                                                                    : absl::GetFlag(FLAGS_family_report_seeds)));
  UAVTRACK_ASSIGN_OR_RETURN(options.detectors, FamilyDetectors());
  options.tracker = tracker;
  UAVTRACK_ASSIGN_OR_RETURN(options.associations, AssociationsFromFlags());
  options.mocap_dir = absl::GetFlag(FLAGS_mocap_dir);
  options.num_scans = scans;
  options.jobs = jobs;
  const auto start = std::chrono::steady_clock::now();
  const bool tty = isatty(fileno(stderr));
  options.progress = [&](size_t done, size_t total) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (tty || done == total || done % 10 == 0) {
      std::fprintf(stderr, "%s[%4.0f s] families: %zu of %zu scenarios%s", tty ? "\r" : "", s, done, total,
                   tty && done < total ? "" : "\n");
    }
  };
  UAVTRACK_ASSIGN_OR_RETURN(const experiment::FamilyExperimentResults results,
                            experiment::RunFamilyExperiment(options));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string report = experiment::FormatFamilyReport(results, config::kDefaultPreset, command, seconds);
  UAVTRACK_RETURN_IF_ERROR(io::WriteTextFileAtomically(out + "/families.md", report));
  UAVTRACK_RETURN_IF_ERROR(io::WriteTextFileAtomically(out + "/families.csv", experiment::FamilyRunsCsv(results)));
  std::printf("families report: %s/families.md (%.0f s)\n", out.c_str(), seconds);
  return absl::OkStatus();
}

// --scans, with --quick's default.
absl::StatusOr<int> ScansFromFlags(bool quick) {
  int scans = absl::GetFlag(FLAGS_scans);
  if (scans < 0) return absl::InvalidArgumentError(absl::StrCat("--scans = ", scans, ": must be >= 0"));
  if (scans == 0 && quick) scans = kQuickScans;
  return scans;
}

// --jobs, 0 meaning one per hardware thread.
absl::StatusOr<int> JobsFromFlags() {
  int jobs = absl::GetFlag(FLAGS_jobs);
  if (jobs < 0) return absl::InvalidArgumentError(absl::StrCat("--jobs = ", jobs, ": must be >= 0"));
  if (jobs == 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  return jobs;
}

// Job 0 is the flight; jobs 1-4 the tracking scenarios. The longest first
// would balance two workers better, but the order is the report's.
std::vector<std::string> ScenarioNames() {
  std::vector<std::string> names = {"flight"};
  for (const std::string& name : sim::TrackingScenarioNames()) names.push_back(name);
  return names;
}

// What each scenario of `names` runs: its spec, and its log, detectors,
// associations and tracker; progress to its slot of `progress`.
struct ScenarioPlan {
  std::vector<sim::ScenarioSpec> specs;
  std::vector<experiment::ScenarioRunOptions> options;
};

absl::StatusOr<ScenarioPlan> PlanScenarios(const std::vector<std::string>& names, const std::string& out, int scans,
                                           const v1::TrackerConfig& tracker,
                                           const std::vector<v1::AssociationMethod>& associations,
                                           Progress& progress) {
  UAVTRACK_ASSIGN_OR_RETURN(std::vector<experiment::NamedDetector> flight_detectors, experiment::TableIDetectors());
  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<experiment::NamedDetector> sweep, experiment::MinPtsSweepDetectors());
  flight_detectors.insert(flight_detectors.end(), sweep.begin(), sweep.end());
  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<experiment::NamedDetector> tracking_detectors,
                            experiment::TableIIIDetectors());
  ScenarioPlan plan;
  plan.options.resize(names.size());
  sim::PresetOptions preset;
  preset.mocap_dir = absl::GetFlag(FLAGS_mocap_dir);
  preset.num_scans = scans;
  for (size_t i = 0; i < names.size(); ++i) {
    UAVTRACK_ASSIGN_OR_RETURN(sim::ScenarioSpec spec, sim::MakeScenarioPreset(names[i], preset));
    plan.specs.push_back(std::move(spec));
    experiment::ScenarioRunOptions& o = plan.options[i];
    o.log_dir = absl::StrCat(out, "/logs/", names[i]);
    o.seed = absl::GetFlag(FLAGS_seed);
    o.detectors = i == 0 ? flight_detectors : tracking_detectors;
    o.associations = associations;
    o.tracker = tracker;
    o.progress = [&progress, i](const std::string& phase, size_t done, size_t total) {
      progress.Update(i, phase, done, total);
    };
  }
  return plan;
}

// Before the long part: a results directory that cannot be made fails now,
// and the previous run's tables, report, figures, detections and tracks go,
// so that they can never be read as describing the logs this run replaces.
absl::Status ClearPreviousResults(const std::string& out) {
  UAVTRACK_RETURN_IF_ERROR(io::CreateDirectories(out + "/logs"));
  for (const char* stale :
       {"report.md", "table1.csv", "table3.csv", "figures", "detections", "tracks", "families.md", "families.csv"}) {
    std::error_code ec;
    std::filesystem::remove_all(absl::StrCat(out, "/", stale), ec);
    if (ec) return absl::PermissionDeniedError(absl::StrCat(out, "/", stale, ": cannot remove the previous run's: ", ec.message()));
  }
  return absl::OkStatus();
}

// Every scenario of `plan` on `jobs` threads, each taking the next scenario
// not yet started.
std::vector<absl::StatusOr<experiment::ScenarioRun>> RunScenarios(const ScenarioPlan& plan, int jobs) {
  const size_t count = plan.specs.size();
  std::vector<absl::StatusOr<experiment::ScenarioRun>> runs(count, absl::UnknownError("not run"));
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < count; i = next++) runs[i] = experiment::RunScenario(plan.specs[i], plan.options[i]);
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(count)); ++j) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  return runs;
}

// The runs (the flight first) into `results`, writing each run's detections,
// tracks and figures on the way.
absl::Status CollectRuns(const std::string& out, std::vector<absl::StatusOr<experiment::ScenarioRun>> runs,
                         experiment::ExperimentResults& results) {
  for (const auto& run : runs) {
    if (!run.ok()) return run.status();
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    UAVTRACK_RETURN_IF_ERROR(WriteRunFiles(out, *runs[i]));
    if (i == 0) {
      results.flight = *std::move(runs[i]);
      continue;
    }
    UAVTRACK_ASSIGN_OR_RETURN(std::vector<std::string> figures, WriteFigures(out, *runs[i]));
    results.figures.push_back(std::move(figures));
    results.tracking.push_back(*std::move(runs[i]));
  }
  return absl::OkStatus();
}

absl::Status WriteTablesAndReport(const std::string& out, const experiment::ExperimentResults& results) {
  UAVTRACK_RETURN_IF_ERROR(io::WriteTextFileAtomically(out + "/table1.csv", TableICsv(results.flight)));
  UAVTRACK_RETURN_IF_ERROR(io::WriteTextFileAtomically(out + "/table3.csv", TableIIICsv(results.tracking)));
  return io::WriteTextFileAtomically(out + "/report.md", experiment::FormatReport(results));
}

void PrintTables(const std::string& out, const experiment::ExperimentResults& results) {
  std::printf("== scenarios\n%s\n", experiment::FormatScenarioFacts(results).c_str());
  std::printf("== Table I (flight)\n%s\n", experiment::FormatTableI(results.flight).c_str());
  std::printf("== minPts sweep (flight)\n%s\n", experiment::FormatMinPtsSweep(results.flight).c_str());
  std::printf("== detection on the tracking scenarios\n%s\n",
              experiment::FormatTrackingDetection(results.tracking).c_str());
  std::printf("== Table III (ours)\n%s\n", experiment::FormatTableIII(results.tracking).c_str());
  std::printf("== aggregates\n%s\n", experiment::FormatAggregates(results.tracking).c_str());
  std::printf("== findings\n%s\n", experiment::FormatFindings(results.flight, results.tracking).c_str());
  std::printf("report: %s/report.md (%.0f s)\n", out.c_str(), results.seconds);
}

absl::Status Run(const std::string& command) {
  const std::string out = absl::GetFlag(FLAGS_out);
  if (out.empty()) return absl::InvalidArgumentError("--out is empty");
  const bool quick = absl::GetFlag(FLAGS_quick);
  UAVTRACK_ASSIGN_OR_RETURN(const int scans, ScansFromFlags(quick));
  UAVTRACK_ASSIGN_OR_RETURN(const int jobs, JobsFromFlags());
  UAVTRACK_ASSIGN_OR_RETURN(const v1::TrackerConfig tracker, TrackerConfigFromFlags());
  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<v1::AssociationMethod> associations, AssociationsFromFlags());
  UAVTRACK_RETURN_IF_ERROR(config::ValidateTrackerConfig(tracker));

  const std::vector<std::string> names = ScenarioNames();
  Progress progress(names);
  UAVTRACK_ASSIGN_OR_RETURN(const ScenarioPlan plan,
                            PlanScenarios(names, out, scans, tracker, associations, progress));
  UAVTRACK_RETURN_IF_ERROR(ClearPreviousResults(out));
  std::vector<absl::StatusOr<experiment::ScenarioRun>> runs = RunScenarios(plan, jobs);
  progress.Done();

  experiment::ExperimentResults results;
  results.command = command;
  results.quick = quick || absl::GetFlag(FLAGS_scans) > 0;
  results.seed = absl::GetFlag(FLAGS_seed);
  UAVTRACK_RETURN_IF_ERROR(CollectRuns(out, std::move(runs), results));
  results.seconds = progress.Seconds();
  UAVTRACK_RETURN_IF_ERROR(WriteTablesAndReport(out, results));
  PrintTables(out, results);
  if (!absl::GetFlag(FLAGS_families)) return absl::OkStatus();
  return RunFamilies(out, command, quick, scans, jobs, tracker);
}

}  // namespace
}  // namespace uavtrack

int main(int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  args[0] = "uavtrack_experiment";
  const std::string command = absl::StrJoin(args, " ");
  uavtrack::cli::ParseCommandLine(argc, argv, uavtrack::kUsage);
  if (absl::Status s = uavtrack::Run(command); !s.ok()) return uavtrack::cli::ReportError(s);
  return 0;
}

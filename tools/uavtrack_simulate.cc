// uavtrack_simulate: writes a simulated recorded log (the project's log
// format, with ground truth) of a scenario preset or of a scenario family's
// draw, for the detector and tracker to run on without a sensor.
#include <cstdio>
#include <string>
#include <unistd.h>

#include "absl/flags/flag.h"
#include "absl/strings/str_join.h"
#include "lib/cli/command_line.h"
#include "lib/sim/scenario.h"
#include "lib/sim/scenario_family.h"
#include "lib/sim/scenario_log.h"
#include "lib/sim/scenario_presets.h"
#include "lib/sim/scenario_stats.h"

ABSL_FLAG(std::string, scenario, "",
          "Scenario preset (default flight): flight (one target on a real recorded flight, 776 scans: the paper's "
          "real-world experiment), sc1-occlusion (968), sc2-crossings (1708), sc3-separated (832), sc4-moderate "
          "(1305): the paper's four two-UAV tracking scenarios. --list describes them. Not with --family.");
ABSL_FLAG(std::string, family, "",
          "Scenario family instead of a preset: urban, park, patrol or mast (1200 scans each). Every parameter of "
          "the scene (targets, paths, hovers, buildings, walls, trees, cars, sensor faults) is drawn from --seed, "
          "which also seeds the sensor noise: the same family and seed write the same log. Not with --scenario.");
ABSL_FLAG(std::string, out, "", "Directory to write the log into. Required.");
ABSL_FLAG(bool, overwrite, false, "Replace a log already in --out.");
ABSL_FLAG(uint64_t, seed, 1,
          "Seed of the sensor noise, and with --family of the family's draw; the same seed writes the same log.");
ABSL_FLAG(int, scans, 0,
          "Number of scans; 0: the preset's or family's own length. Fewer play a prefix of the same motion.");
ABSL_FLAG(std::string, mocap_dir, UAVTRACK_SOURCE_DIR "/data/mocap",
          "Directory of the recorded flights (t_ns,x,y,z CSV) that 'flight', 'sc3-separated' and the families "
          "replay.");
ABSL_FLAG(bool, list, false, "Print the scenario presets and families with a line each and exit.");

namespace uavtrack {
namespace {

constexpr char kUsage[] =
    "uavtrack_simulate --out DIR [--scenario flight | --family urban|park|patrol|mast] [--seed N]\n"
    "                  [--scans N] [--overwrite]\n\n"
    "Simulates a Livox Mid-360 (360 x 59 degree non-repetitive pattern, 200,000 points/s, 2 cm\n"
    "range noise) on an observer UAV over a scene with buildings, trees, pedestrians and target\n"
    "UAVs, and writes a recorded log: scans.csv, scans/*.pcd, ego_poses.txt, ground_truth.csv.\n"
    "--scenario plays a fixed preset; --family draws a scene of that family from --seed (targets\n"
    "of 250-550 mm at 5-40 m, hovers, walls, swaying trees, cars that park and leave, ray dropout\n"
    "and a noisy ego pose in the log). Prints each target's visibility, range, returns per scan\n"
    "and gaps, the targets' separation, and each target's returns per visible scan binned\n"
    "0/1/2/3/4/5+. Exit status 0 on success, 1 on any error.";

int List() {
  sim::PresetOptions options;
  options.mocap_dir = absl::GetFlag(FLAGS_mocap_dir);
  for (const std::string& name : sim::ScenarioPresetNames()) {
    absl::StatusOr<sim::ScenarioSpec> spec = sim::MakeScenarioPreset(name, options);
    if (!spec.ok()) return cli::ReportError(spec.status());
    std::printf("%-14s %5d scans  %s\n", name.c_str(), spec->num_scans, spec->description.c_str());
  }
  for (const std::string& name : sim::ScenarioFamilyNames()) {
    std::printf("%-14s %5d scans  family (--family %s): %s\n", name.c_str(), sim::kFamilyScans, name.c_str(),
                sim::DescribeScenarioFamily(name).c_str());
  }
  return 0;
}

// The spec that --scenario or --family names.
absl::StatusOr<sim::ScenarioSpec> ChosenSpec() {
  const std::string family = absl::GetFlag(FLAGS_family);
  const std::string scenario = absl::GetFlag(FLAGS_scenario);
  if (!family.empty() && !scenario.empty()) {
    return absl::InvalidArgumentError("--family and --scenario: give one");
  }
  if (!family.empty()) {
    sim::FamilyOptions options;
    options.mocap_dir = absl::GetFlag(FLAGS_mocap_dir);
    options.num_scans = absl::GetFlag(FLAGS_scans);
    return sim::MakeFamilyScenario(family, absl::GetFlag(FLAGS_seed), options);
  }
  sim::PresetOptions preset;
  preset.mocap_dir = absl::GetFlag(FLAGS_mocap_dir);
  preset.num_scans = absl::GetFlag(FLAGS_scans);
  return sim::MakeScenarioPreset(scenario.empty() ? "flight" : scenario, preset);
}

int Run() {
  if (absl::GetFlag(FLAGS_list)) return List();
  if (absl::GetFlag(FLAGS_out).empty()) return cli::ReportError(absl::InvalidArgumentError("--out is required (see --help)"));
  absl::StatusOr<sim::ScenarioSpec> spec = ChosenSpec();
  if (!spec.ok()) return cli::ReportError(spec.status());
  absl::StatusOr<sim::Scenario> scenario = sim::Scenario::Create(*std::move(spec), absl::GetFlag(FLAGS_seed));
  if (!scenario.ok()) return cli::ReportError(scenario.status());

  const bool tty = isatty(fileno(stderr));
  absl::StatusOr<sim::ScenarioStats> stats = sim::RecordScenario(
      *scenario, absl::GetFlag(FLAGS_out), absl::GetFlag(FLAGS_overwrite), [tty](size_t done, size_t total) {
        if (tty && (done % 50 == 0 || done == total)) std::fprintf(stderr, "\r  scan %zu/%zu", done, total);
      });
  if (tty) std::fprintf(stderr, "\n");
  if (!stats.ok()) return cli::ReportError(stats.status());

  std::printf("wrote %s: %s, %d scans\n", absl::GetFlag(FLAGS_out).c_str(), scenario->spec().name.c_str(),
              scenario->num_scans());
  if (!absl::GetFlag(FLAGS_family).empty()) std::printf("%s\n", scenario->spec().description.c_str());
  std::printf("%s", stats->Format().c_str());
  return 0;
}

}  // namespace
}  // namespace uavtrack

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, uavtrack::kUsage);
  return uavtrack::Run();
}

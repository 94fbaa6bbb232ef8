// uavtrack_simulate: writes a simulated recorded log (the project's log
// format, with ground truth) of a scenario, for the detector and tracker to
// run on without a sensor.
#include <cstdio>
#include <map>
#include <string>
#include <unistd.h>

#include "absl/flags/flag.h"
#include "lib/cli/command_line.h"
#include "lib/io/recorded_log.h"
#include "lib/sim/flight_scenario.h"

ABSL_FLAG(std::string, scenario, "flight",
          "Scenario to simulate. 'flight': one F450-class target on a real motion-capture track seen by an "
          "inverted Mid-360 on a hovering observer, 776 scans at 10 Hz (the paper's real-world experiment).");
ABSL_FLAG(std::string, out, "", "Directory to write the log into. Required.");
ABSL_FLAG(bool, overwrite, false, "Replace a log already in --out.");
ABSL_FLAG(uint64_t, seed, 1, "Seed of the sensor noise; the same seed writes the same log.");
ABSL_FLAG(int, scans, 776, "Number of scans.");
ABSL_FLAG(std::string, mocap, UAVTRACK_SOURCE_DIR "/data/mocap/holybro_track_1.csv",
          "Motion-capture track (t_ns,x,y,z) the target flies.");

namespace uavtrack {
namespace {

constexpr char kUsage[] =
    "uavtrack_simulate --out DIR [--scenario flight] [--seed N] [--scans N] [--overwrite]\n\n"
    "Simulates a Livox Mid-360 (360 x 59 degree non-repetitive pattern, 200,000 points/s, 2 cm\n"
    "range noise) over a scene with buildings, trees, pedestrians and target UAVs, and writes a\n"
    "recorded log: scans.csv, scans/*.pcd, ego_poses.txt, ground_truth.csv. Prints the target's\n"
    "visibility and its returns per scan. Exit status 0 on success, 1 on any error.";

int Run() {
  if (absl::GetFlag(FLAGS_out).empty()) return cli::ReportError(absl::InvalidArgumentError("--out is required (see --help)"));
  if (absl::GetFlag(FLAGS_scenario) != "flight") {
    return cli::ReportError(absl::InvalidArgumentError("--scenario: unknown; known scenarios: flight"));
  }
  sim::FlightOptions options;
  options.seed = absl::GetFlag(FLAGS_seed);
  options.num_scans = absl::GetFlag(FLAGS_scans);
  options.mocap_path = absl::GetFlag(FLAGS_mocap);
  absl::StatusOr<sim::FlightScenario> scenario = sim::FlightScenario::Create(options);
  if (!scenario.ok()) return cli::ReportError(scenario.status());

  io::RecordedLogWriter::Options write;
  write.overwrite = absl::GetFlag(FLAGS_overwrite);
  absl::StatusOr<io::RecordedLogWriter> writer = io::RecordedLogWriter::Create(absl::GetFlag(FLAGS_out), write);
  if (!writer.ok()) return cli::ReportError(writer.status());

  const bool tty = isatty(fileno(stderr));
  int64_t visible = 0, target_scans = 0;
  std::map<int, int64_t> returns;  // returns on a visible target -> scans
  for (int k = 0; k < scenario->num_scans(); ++k) {
    absl::StatusOr<sim::SimFrame> frame = scenario->Next();
    if (!frame.ok()) return cli::ReportError(frame.status());
    if (absl::Status s = writer->Add(frame->scan, frame->sensor_pose, frame->truth); !s.ok()) return cli::ReportError(s);
    for (size_t t = 0; t < frame->truth.size(); ++t) {
      ++target_scans;
      if (!frame->truth[t].visible) continue;
      ++visible;
      ++returns[frame->returns_per_target[t]];
    }
    if (tty && ((k + 1) % 50 == 0 || k + 1 == scenario->num_scans())) {
      std::fprintf(stderr, "\r  scan %d/%d", k + 1, scenario->num_scans());
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  if (absl::Status s = writer->Finish(); !s.ok()) return cli::ReportError(s);

  std::printf("wrote %s: %d scans, target visible in %lld of %lld target-scans (%.1f%%)\n",
              absl::GetFlag(FLAGS_out).c_str(), scenario->num_scans(), static_cast<long long>(visible),
              static_cast<long long>(target_scans), target_scans ? 100.0 * visible / target_scans : 0.0);
  std::printf("returns on the visible target per scan (exact, from the ray caster):");
  for (const auto& [n, count] : returns) {
    std::printf("  %d: %lld (%.1f%%)", n, static_cast<long long>(count), 100.0 * count / visible);
  }
  std::printf("\n");
  return 0;
}

}  // namespace
}  // namespace uavtrack

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, uavtrack::kUsage);
  return uavtrack::Run();
}

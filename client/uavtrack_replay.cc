// uavtrack_replay: streams a recorded log to a session of uavtrack_server at
// its recorded pace, N times faster, or as fast as the server answers, and
// writes the tracks it gets back.
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/connection_flags.h"
#include "client/session_config_flags.h"
#include "client/log_replay.h"
#include "lib/cli/command_line.h"
#include "lib/client/session_follower.h"
#include "lib/core/status_macros.h"
#include "lib/input/log_flags.h"
#include "lib/io/track_file.h"
#include "lib/io/tum_file.h"

// --log, --poses, --fixed_pose and the ROS recording flags: lib/input/log_flags.h.
ABSL_FLAG(std::string, pcd_dir, "",
          "Instead of --log: a directory of <t_ns>.pcd or <seconds>.<fraction>.pcd files, with --poses or "
          "--fixed_pose.");
ABSL_FLAG(double, speed, 1.0, "1: the recorded pace; 4: four times faster; 0: as fast as the server answers.");
ABSL_FLAG(std::string, ticket, "",
          "Ticket file of an existing session (uavtrack_session create). Empty: create a session here.");
ABSL_FLAG(std::string, ticket_out, "", "Write the ticket of the session created here to this file (0600).");
ABSL_FLAG(bool, keep_session, false, "Leave a session created here open at the end (default: close it).");
ABSL_FLAG(std::string, sensor_id, "", "Sensor id of the scans (a log holds one sensor). Empty: as recorded.");
ABSL_FLAG(std::string, tracks_out, "", "Write every frame's tracks (all statuses) to this CSV (tools' track format).");

namespace {

constexpr char kUsage[] =
    "uavtrack_replay --log PATH | --pcd_dir DIR (--poses FILE.tum | --fixed_pose \"x y z qx qy qz qw\")\n"
    "                [--speed 1] [--server 127.0.0.1:50051]\n"
    "                [--ticket FILE | --preset S1 ...] [--tracks_out tracks.csv]\n\n"
    "Streams recorded scans with their ego poses to a session through one Process stream and collects the\n"
    "track frames. Shows a progress bar (scans/s, ETA) on a terminal, nothing otherwise. Exit 0 when every\n"
    "scan was sent and answered, 1 on a usage or input error or a refusal by the server (its status printed).";

// --log, or --pcd_dir with --poses or --fixed_pose.
absl::StatusOr<std::unique_ptr<uavtrack::client::ScanSource>> OpenSource() {
  using namespace uavtrack;
  UAVTRACK_ASSIGN_OR_RETURN(const input::LogOptions options, input::LogOptionsFromFlags());
  if (!absl::GetFlag(FLAGS_log).empty()) return client::OpenLog(absl::GetFlag(FLAGS_log), options);
  const std::string dir = absl::GetFlag(FLAGS_pcd_dir);
  if (options.tum_poses.empty() == !options.fixed_pose.has_value()) {
    return absl::InvalidArgumentError(
        "--pcd_dir needs one of --poses FILE.tum (a moving sensor) or --fixed_pose \"x y z qx qy qz qw\" "
        "(a static one)");
  }
  if (!options.tum_poses.empty()) return client::OpenPcdDirectory(dir, options.tum_poses);
  return client::OpenPcdDirectory(dir, *options.fixed_pose);
}

int Run() {
  using namespace uavtrack;
  std::unique_ptr<client::ScanSource> source;
  if (!absl::GetFlag(FLAGS_log).empty() == !absl::GetFlag(FLAGS_pcd_dir).empty()) {
    return cli::ReportError(absl::InvalidArgumentError("give one of --log or --pcd_dir"));
  }
  absl::StatusOr<std::unique_ptr<client::ScanSource>> opened = OpenSource();
  if (!opened.ok()) return cli::ReportError(opened.status());
  source = *std::move(opened);
  for (const std::string& note : source->Notes()) std::fprintf(stderr, "%s\n", note.c_str());
  if (absl::GetFlag(FLAGS_speed) < 0) return cli::ReportError(absl::InvalidArgumentError("--speed must be >= 0"));

  client::SessionTicket ticket;
  const bool created = absl::GetFlag(FLAGS_ticket).empty();
  std::unique_ptr<v1::PerceptionService::Stub> stub;
  if (!created) {
    // The ticket names the replica that owns its session: that is where to go.
    client::SessionFollower follower(
        absl::GetFlag(FLAGS_ticket), [](const client::SessionTicket& t) { return client::ConnectionFromFlags(&t); },
        nullptr);
    if (absl::Status opened = follower.Open(); !opened.ok()) return cli::ReportError(opened);
    ticket = follower.ticket();
    stub = v1::PerceptionService::NewStub(follower.channel());
  } else {
    absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = client::OpenChannel(client::ConnectionFromFlags());
    if (!channel.ok()) return cli::ReportError(channel.status());
    stub = v1::PerceptionService::NewStub(*channel);
  }
  if (created) {
    absl::StatusOr<v1::SessionConfig> config = client::SessionConfigFromFlags();
    if (!config.ok()) return cli::ReportError(config.status());
    absl::StatusOr<client::SessionTicket> made = client::CreateSession(*stub, *config);
    if (!made.ok()) return cli::ReportError(made.status());
    ticket = *made;
    if (!absl::GetFlag(FLAGS_ticket_out).empty()) {
      if (absl::Status s = client::WriteTicket(absl::GetFlag(FLAGS_ticket_out), ticket); !s.ok()) {
        return cli::ReportError(s);
      }
    }
  }

  client::ReplayOptions options;
  options.speed = absl::GetFlag(FLAGS_speed);
  options.sensor_id = absl::GetFlag(FLAGS_sensor_id);
  const bool terminal = isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  if (terminal) {
    options.progress = [start](const client::ReplayProgress& p) {
      if (p.sent % 10 != 0 && p.sent != p.total) return;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = elapsed > 0 ? p.sent / elapsed : 0.0;
      const int filled = static_cast<int>(30.0 * p.sent / std::max<size_t>(p.total, 1));
      std::fprintf(stderr, "\r[%s%s] %zu/%zu scans, %.1f scans/s, ETA %.0f s ", std::string(filled, '#').c_str(),
                   std::string(30 - filled, ' ').c_str(), p.sent, p.total, rate,
                   rate > 0 ? (p.total - p.sent) / rate : 0.0);
    };
  }
  absl::StatusOr<client::ReplayResult> result = client::ReplayScans(*stub, ticket, *source, options);
  if (terminal) std::fputc('\n', stderr);
  if (created && !absl::GetFlag(FLAGS_keep_session)) {
    if (absl::Status s = client::CloseSession(*stub, ticket); !s.ok() && result.ok()) return cli::ReportError(s);
  }
  if (!result.ok()) return cli::ReportError(result.status());
  if (!absl::GetFlag(FLAGS_tracks_out).empty()) {
    if (absl::Status s = io::WriteTrackFile(absl::GetFlag(FLAGS_tracks_out), result->tracks); !s.ok()) {
      return cli::ReportError(s);
    }
  }
  std::printf("replayed %zu scans to session %s: %zu frames, %zu track rows\n", result->scans_sent,
              ticket.session_id.c_str(), result->frames.size(), result->tracks.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, kUsage);
  return Run();
}

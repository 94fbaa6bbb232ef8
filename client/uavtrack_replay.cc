// uavtrack_replay: streams a recorded log to a session of uavtrack_server at
// its recorded pace, N times faster, or as fast as the server answers, and
// writes the tracks it gets back.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/connection_flags.h"
#include "client/log_replay.h"
#include "client/progress_line.h"
#include "client/session_config_flags.h"
#include "lib/cli/command_line.h"
#include "lib/cli/stop_signals.h"
#include "lib/cli/terminal.h"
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
    "track frames; prints \"streaming N scans to session ID\" on stdout when it starts. Shows a progress bar\n"
    "(scans/s, ETA) on a terminal, nothing otherwise. SIGINT (Ctrl-C) or SIGTERM stops the sending: the frames\n"
    "of the scans sent are still collected (up to 5 s), --tracks_out written, a session created here closed\n"
    "(unless --keep_session), and it exits 130. Exit 0 when every scan was sent and answered, 1 on a usage or\n"
    "input error or a refusal by the server (its status printed).";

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

// The session the scans go to: the one of --ticket, or one created here
// from the session-config flags (its ticket to --ticket_out).
struct Target {
  std::unique_ptr<uavtrack::v1::PerceptionService::Stub> stub;
  uavtrack::client::SessionTicket ticket;
  bool created = false;
};

absl::StatusOr<Target> OpenTarget() {
  using namespace uavtrack;
  Target target;
  target.created = absl::GetFlag(FLAGS_ticket).empty();
  if (!target.created) {
    // The ticket names the replica that owns its session: that is where to go.
    client::SessionFollower follower(
        absl::GetFlag(FLAGS_ticket), [](const client::SessionTicket& t) { return client::ConnectionFromFlags(&t); },
        nullptr);
    UAVTRACK_RETURN_IF_ERROR(follower.Open());
    target.ticket = follower.ticket();
    target.stub = v1::PerceptionService::NewStub(follower.channel());
    return target;
  }
  UAVTRACK_ASSIGN_OR_RETURN(std::shared_ptr<grpc::Channel> channel, client::OpenChannel(client::ConnectionFromFlags()));
  target.stub = v1::PerceptionService::NewStub(channel);
  UAVTRACK_ASSIGN_OR_RETURN(const v1::SessionConfig config, client::SessionConfigFromFlags());
  UAVTRACK_ASSIGN_OR_RETURN(target.ticket, client::CreateSession(*target.stub, config));
  if (!absl::GetFlag(FLAGS_ticket_out).empty()) {
    UAVTRACK_RETURN_IF_ERROR(client::WriteTicket(absl::GetFlag(FLAGS_ticket_out), target.ticket));
  }
  return target;
}

// The progress bar on stderr when it is a terminal: redrawn in place at
// most ten times a second, as wide as the terminal is at each drawing.
class ProgressBar {
 public:
  ProgressBar() : on_(isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()) {}

  void Draw(const uavtrack::client::ReplayProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (!on_ || (p.sent != p.total && now - drawn_ < std::chrono::milliseconds(100))) return;
    drawn_ = now;
    Put(p.sent, p.total, "", "");
  }
  // The last drawing, left on its own line.
  void Finish(size_t sent, size_t total, const std::string& ending) {
    if (on_) Put(sent, total, ending, "\n");
  }

 private:
  void Put(size_t sent, size_t total, const std::string& ending, const char* after) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::string line =
        uavtrack::client::ProgressLine(sent, total, elapsed, uavtrack::cli::TerminalColumns(STDERR_FILENO), ending);
    std::fprintf(stderr, "\r%s\x1b[K%s", line.c_str(), after);
    std::fflush(stderr);
  }

  const bool on_;
  const std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point drawn_{};
};

int Run(const uavtrack::cli::StopSignals& signals) {
  using namespace uavtrack;
  if (!absl::GetFlag(FLAGS_log).empty() == !absl::GetFlag(FLAGS_pcd_dir).empty()) {
    return cli::ReportError(absl::InvalidArgumentError("give one of --log or --pcd_dir"));
  }
  absl::StatusOr<std::unique_ptr<client::ScanSource>> source = OpenSource();
  if (!source.ok()) return cli::ReportError(source.status());
  for (const std::string& note : (*source)->Notes()) std::fprintf(stderr, "%s\n", note.c_str());
  if (absl::GetFlag(FLAGS_speed) < 0) return cli::ReportError(absl::InvalidArgumentError("--speed must be >= 0"));
  absl::StatusOr<Target> target = OpenTarget();
  if (!target.ok()) return cli::ReportError(target.status());

  std::printf("streaming %zu scans to session %s\n", (*source)->size(), target->ticket.session_id.c_str());
  std::fflush(stdout);
  ProgressBar bar;
  client::ReplayOptions options;
  options.speed = absl::GetFlag(FLAGS_speed);
  options.sensor_id = absl::GetFlag(FLAGS_sensor_id);
  options.progress = [&bar](const client::ReplayProgress& p) { bar.Draw(p); };
  options.stop = &signals.requested();
  absl::StatusOr<client::ReplayResult> result = client::ReplayScans(*target->stub, target->ticket, **source, options);
  const bool interrupted = result.ok() && result->interrupted;
  bar.Finish(result.ok() ? result->scans_sent : 0, (*source)->size(),
             !result.ok()  ? "failed"
             : interrupted ? "interrupted"
                           : "done");
  // What it got is written first: closing the session may fail.
  absl::Status written;
  if (result.ok() && !absl::GetFlag(FLAGS_tracks_out).empty()) {
    written = io::WriteTrackFile(absl::GetFlag(FLAGS_tracks_out), result->tracks);
  }
  const bool close = target->created && !absl::GetFlag(FLAGS_keep_session);
  absl::Status closed = close ? client::CloseSession(*target->stub, target->ticket) : absl::OkStatus();
  if (!result.ok()) return cli::ReportError(result.status());
  if (!written.ok()) return cli::ReportError(written);
  if (!closed.ok()) return cli::ReportError(closed);
  if (interrupted) {
    std::printf("interrupted (%s) after %zu of %zu scans sent to session %s: %zu frames, %zu track rows; %s\n",
                signals.signal() == SIGINT ? "SIGINT" : "SIGTERM", result->scans_sent, (*source)->size(),
                target->ticket.session_id.c_str(), result->frames.size(), result->tracks.size(),
                close ? "session closed" : "session left open");
    return 128 + SIGINT;  // the shell's code for an interrupted program, for SIGTERM too
  }
  std::printf("replayed %zu scans to session %s: %zu frames, %zu track rows\n", result->scans_sent,
              target->ticket.session_id.c_str(), result->frames.size(), result->tracks.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, kUsage);
  // Before the first channel starts gRPC's threads: they inherit the mask.
  const uavtrack::cli::StopSignals& signals = uavtrack::cli::StopSignals::Watch();
  return Run(signals);
}

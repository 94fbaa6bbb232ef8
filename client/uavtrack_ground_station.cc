// uavtrack_ground_station: subscribes to the tracks of one or more sessions
// of uavtrack_server, shows them in a live table on a terminal, writes them
// as CSV and JSON lines, draws an SVG map of their history on exit (or on
// SIGUSR1), records them as MCAP for Foxglove Studio, and reconnects with
// back-off when the server goes away.
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/synchronization/mutex.h"
#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "client/client_flags.h"
#include "client/mcap_recording.h"
#include "client/track_board.h"
#include "lib/cli/command_line.h"
#include "lib/client/session_follower.h"
#include "lib/io/track_file.h"
#include "lib/report/xy_plot_svg.h"
#include "lib/wire/service_metadata.h"

ABSL_FLAG(std::vector<std::string>, ticket, {},
          "Ticket file(s) of the session(s) to follow, comma-separated. Required. A ticket file re-read after "
          "the server restarts follows the session that replaced it.");
ABSL_FLAG(std::string, csv, "",
          "Write the tracks (all statuses) as the tools' track CSV; with several sessions, one file each, "
          "the session id before the extension.");
ABSL_FLAG(std::string, jsonl, "", "Write one JSON object per track per frame to this file.");
ABSL_FLAG(std::string, svg, "", "Draw the tracks' history (confirmed) as an SVG map here on exit and on SIGUSR1.");
ABSL_FLAG(std::string, mcap, "",
          "Record the frames as MCAP for Foxglove Studio: detections, tracks (3-sigma ellipsoids, status, "
          "velocity) and the sensor pose on /uavtrack/detections, /uavtrack/tracks and /tf, written as they "
          "come and closed on exit; with several sessions, one file each, the session id before the extension.");
ABSL_FLAG(std::string, table, "auto", "Live table of tracks refreshed in place: auto (on a terminal), on, off.");
ABSL_FLAG(absl::Duration, max_backoff, absl::Seconds(10), "Longest wait between reconnection attempts.");

namespace {

using namespace uavtrack;

constexpr char kUsage[] =
    "uavtrack_ground_station --ticket FILE[,FILE...] [--server 127.0.0.1:50051] [--csv tracks.csv]\n"
    "                        [--jsonl tracks.jsonl] [--svg map.svg] [--mcap run.mcap]\n\n"
    "Follows the tracks of sessions of uavtrack_server. Prints \"subscribed to session ID\" once it misses\n"
    "no frame of it; ends when every session was closed (exit 0), on SIGINT/SIGTERM (exit 0, files\n"
    "written), or on a ticket the server refuses at the start (exit 1). Reconnects with back-off (0.5 s,\n"
    "doubling up to --max_backoff) when the server is unavailable, and says so on stderr.";

std::string PathFor(const std::string& path, const std::string& session, bool several) {
  if (!several) return path;
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? path + "-" + session : path.substr(0, dot) + "-" + session + path.substr(dot);
}

class GroundStation {
 public:
  GroundStation(bool table, bool several) : table_(table), several_(several) {
    if (!absl::GetFlag(FLAGS_jsonl).empty()) jsonl_.open(absl::GetFlag(FLAGS_jsonl), std::ios::trunc);
  }

  // Follows the session of one ticket file until it ends or Stop()
  // (lib/client/session_follower.h has the protocol).
  absl::Status Follow(const std::string& ticket_path) {
    client::FollowOptions options;
    options.max_backoff = absl::ToChronoMilliseconds(absl::GetFlag(FLAGS_max_backoff));
    client::SessionFollower follower(
        ticket_path, [](const client::SessionTicket& ticket) { return client::ConnectionFromFlags(&ticket); },
        [this](const std::string& line) { Say(line); }, options);
    if (absl::Status opened = follower.Open(); !opened.ok()) return opened;
    Register(&follower);
    absl::Status result = absl::OkStatus();
    while (true) {
      const client::SessionTicket ticket = follower.ticket();
      grpc::ClientContext context;
      client::Authorize(context, ticket);
      if (!Track(&context)) break;  // stopping
      v1::SessionRef ref;
      ref.set_session_id(ticket.session_id);
      std::unique_ptr<grpc::ClientReader<v1::TrackFrame>> reader = follower.stub().SubscribeTracks(&context, ref);
      reader->WaitForInitialMetadata();
      if (context.GetServerInitialMetadata().count(wire::kSubscribedKey) > 0) {
        follower.Reached();
        Announce("subscribed to session " + ticket.session_id);
      }
      v1::TrackFrame frame;
      while (reader->Read(&frame)) Take(ticket.session_id, frame);
      const grpc::Status status = reader->Finish();
      Untrack(&context);
      const client::SessionFollower::Decision next = follower.After(status, context);
      if (next.next == client::SessionFollower::Next::kRetry) continue;
      if (next.next == client::SessionFollower::Next::kFail) result = next.error;
      break;
    }
    Unregister(&follower);
    return result;
  }

  // A line on stdout, for scripts that wait for it.
  void Announce(const std::string& line) {
    absl::MutexLock lock(&mutex_);
    std::fprintf(stdout, "%s\n", line.c_str());
    std::fflush(stdout);
  }

  void Stop() {
    absl::MutexLock lock(&mutex_);
    stopping_ = true;
    for (grpc::ClientContext* context : contexts_) context->TryCancel();
    for (client::SessionFollower* follower : followers_) follower->Stop();
  }

  // Writes the CSV and SVG files; the error of the first that fails.
  absl::Status WriteFiles() {
    absl::MutexLock lock(&mutex_);
    const std::vector<std::string> sessions = board_.sessions();
    if (!absl::GetFlag(FLAGS_csv).empty()) {
      for (const std::string& s : sessions) {
        if (absl::Status st = io::WriteTrackFile(PathFor(absl::GetFlag(FLAGS_csv), s, sessions.size() > 1), board_.rows(s));
            !st.ok()) {
          return st;
        }
      }
    }
    if (!absl::GetFlag(FLAGS_svg).empty()) {
      std::vector<TrackEstimate> all;
      for (const std::string& s : sessions) all.insert(all.end(), board_.rows(s).begin(), board_.rows(s).end());
      absl::StatusOr<std::string> svg = report::RenderXyPlotSvg(report::MakeTrackPlot("tracks", {}, all));
      if (!svg.ok()) return svg.status();
      std::ofstream out(absl::GetFlag(FLAGS_svg), std::ios::trunc);
      out << *svg;
      if (!out) return absl::PermissionDeniedError("cannot write " + absl::GetFlag(FLAGS_svg));
    }
    return absl::OkStatus();
  }

  void Say(const std::string& line) {
    absl::MutexLock lock(&mutex_);
    std::fprintf(stderr, "%s\n", line.c_str());
  }

  // Finishes the MCAP files; the first error of a recording.
  absl::Status CloseMcap() {
    absl::MutexLock lock(&mutex_);
    return mcap_.CloseAll();
  }

 private:
  void Take(const std::string& session, const v1::TrackFrame& frame) {
    absl::MutexLock lock(&mutex_);
    if (!absl::GetFlag(FLAGS_mcap).empty()) {
      // Before the board, which keeps one sensor's frame of an instant: the
      // recording keeps every sensor's (client/mcap_recording.h). Several
      // tickets: one file per session, as --csv. One ticket: one file,
      // which a replacing session continues.
      const std::string path = PathFor(absl::GetFlag(FLAGS_mcap), session, several_);
      if (absl::Status s = mcap_.Record(path, session, frame); !s.ok() && mcap_errors_.insert(path).second) {
        std::fprintf(stderr, "error: %s\n", std::string(s.message()).c_str());
      }
    }
    if (!board_.Update(session, frame)) return;
    if (jsonl_.is_open()) jsonl_ << client::TrackBoard::JsonLines(session, frame) << std::flush;
    if (table_) std::fprintf(stdout, "\x1b[H\x1b[2J%s", board_.Table().c_str());
    std::fflush(stdout);
  }
  // A follower Stop() stops; false once stopping.
  void Register(client::SessionFollower* follower) {
    absl::MutexLock lock(&mutex_);
    followers_.insert(follower);
    if (stopping_) follower->Stop();
  }
  void Unregister(client::SessionFollower* follower) {
    absl::MutexLock lock(&mutex_);
    followers_.erase(follower);
  }
  // A call Stop() cancels; false (and not kept) once stopping.
  bool Track(grpc::ClientContext* context) {
    absl::MutexLock lock(&mutex_);
    if (stopping_) return false;
    contexts_.insert(context);
    return true;
  }
  void Untrack(grpc::ClientContext* context) {
    absl::MutexLock lock(&mutex_);
    contexts_.erase(context);
  }

  const bool table_;
  const bool several_;  // sessions of several tickets: a file per session
  absl::Mutex mutex_;  // the board, the files, stdout and stderr, and what Stop() reaches
  bool stopping_ ABSL_GUARDED_BY(mutex_) = false;
  std::set<grpc::ClientContext*> contexts_ ABSL_GUARDED_BY(mutex_);
  std::set<client::SessionFollower*> followers_ ABSL_GUARDED_BY(mutex_);
  client::TrackBoard board_ ABSL_GUARDED_BY(mutex_);
  std::ofstream jsonl_ ABSL_GUARDED_BY(mutex_);
  client::McapRecordings mcap_ ABSL_GUARDED_BY(mutex_);
  std::set<std::string> mcap_errors_ ABSL_GUARDED_BY(mutex_);  // paths whose error was said
};

}  // namespace

int main(int argc, char** argv) {
  cli::ParseCommandLine(argc, argv, kUsage);
  const std::vector<std::string> tickets = absl::GetFlag(FLAGS_ticket);
  if (tickets.empty()) return cli::ReportError(absl::InvalidArgumentError("--ticket is required"));
  const std::string table = absl::GetFlag(FLAGS_table);
  if (table != "auto" && table != "on" && table != "off") {
    return cli::ReportError(absl::InvalidArgumentError("--table: auto, on or off"));
  }
  sigset_t signals;
  sigemptyset(&signals);
  for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&signals, s);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);  // taken by sigwait below

  GroundStation station(table == "on" || (table == "auto" && isatty(STDOUT_FILENO)), tickets.size() > 1);

  std::vector<absl::Status> results(tickets.size());
  std::vector<std::thread> followers;
  std::atomic<size_t> done{0};
  for (size_t i = 0; i < tickets.size(); ++i) {
    followers.emplace_back([&, i] {
      results[i] = station.Follow(tickets[i]);
      if (++done == tickets.size()) kill(getpid(), SIGTERM);  // wakes the sigwait below
    });
  }
  while (true) {
    int signal = 0;
    sigwait(&signals, &signal);
    if (signal == SIGUSR1) {
      if (absl::Status s = station.WriteFiles(); !s.ok()) station.Say("error: " + std::string(s.message()));
      continue;
    }
    break;
  }
  station.Stop();
  for (std::thread& t : followers) t.join();
  absl::Status written = station.WriteFiles();
  if (absl::Status recorded = station.CloseMcap(); written.ok()) written = recorded;
  for (const absl::Status& r : results) {
    if (!r.ok()) return cli::ReportError(r);
  }
  if (!written.ok()) return cli::ReportError(written);
  return 0;
}

// uavtrack_ground_station: subscribes to the tracks of one or more sessions
// of uavtrack_server and hands them to the outputs its flags ask for
// (client/station/): a live table on a terminal, CSV and JSON lines, an SVG
// map, an MCAP recording for Foxglove Studio. It reconnects with back-off
// when the server goes away.
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/statusor.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "client/station/file_outputs.h"
#include "client/station/ground_station.h"
#include "client/station/mavlink_output.h"
#include "client/station/mcap_output.h"
#include "client/station/svg_output.h"
#include "client/station/table_output.h"
#include "client/station/web_map_output.h"
#include "lib/cli/command_line.h"

ABSL_FLAG(std::vector<std::string>, ticket, {},
          "Ticket file(s) of the session(s) to follow, comma-separated. Required. A ticket file re-read after "
          "the server restarts follows the session that replaced it.");
ABSL_FLAG(std::string, csv, "",
          "Write the tracks (all statuses) as the tools' track CSV, rows appended as frames arrive; with "
          "several sessions, one file each, the session id before the extension.");
ABSL_FLAG(std::string, jsonl, "", "Write one JSON object per track per frame to this file, as frames arrive.");
ABSL_FLAG(std::string, svg, "",
          "Draw the confirmed tracks' history and the sensors' paths as an SVG map here: rewritten every 2 s "
          "while frames come, on SIGUSR1 and on exit.");
ABSL_FLAG(std::string, mcap, "",
          "Record the frames as MCAP for Foxglove Studio: detections, tracks (3-sigma ellipsoids, status, "
          "velocity) and the sensor pose on /uavtrack/detections, /uavtrack/tracks and /tf, written as they "
          "come and closed on exit; with several sessions, one file each, the session id before the extension.");
ABSL_FLAG(std::string, table, "auto", "Live table of tracks refreshed in place: auto (on a terminal), on, off.");
ABSL_FLAG(absl::Duration, max_backoff, absl::Seconds(10), "Longest wait between reconnection attempts.");
ABSL_FLAG(std::string, mavlink, "",
          "Send the confirmed tracks as MAVLink 2 ADSB_VEHICLE (and a HEARTBEAT each second) to udp:HOST:PORT, "
          "e.g. udp:127.0.0.1:14550 for QGroundControl or Mission Planner (docs/mavlink.md). Needs --origin.");
ABSL_FLAG(std::string, origin, "",
          "LAT,LON,ALT of G's origin for --mavlink: degrees, degrees, metres above the WGS 84 ellipsoid; G is "
          "taken as east-north-up there.");
ABSL_FLAG(int, mavlink_system_id, 1,
          "MAVLink system id of --mavlink's messages (1..255): QGroundControl shows ADSB_VEHICLE only from the "
          "system id of a vehicle it is connected to.");
ABSL_FLAG(int, mavlink_component_id, 156,
          "MAVLink component id of --mavlink's messages (1..255; 156 is MAV_COMP_ID_ADSB).");
ABSL_FLAG(std::string, http, "",
          "Serve a live web map at HOST:PORT (port 0: any free one), printed as \"web map at "
          "http://HOST:PORT/\" once listening. A non-loopback address needs --http_token.");
ABSL_FLAG(std::string, http_token, "",
          "Token every web map request must carry: ?token=TOKEN on the first page load (then a cookie) "
          "or Authorization: Bearer TOKEN; else 401. At least 16 of A-Z a-z 0-9 . _ ~ -. Plain HTTP: "
          "tunnel it (ssh -L) or put a TLS proxy in front to cross a network.");
ABSL_FLAG(double, trail, 30.0, "Seconds of scan time of each track's path the web map keeps and draws.");

namespace {

using namespace uavtrack;

constexpr char kUsage[] =
    "uavtrack_ground_station --ticket FILE[,FILE...] [--server 127.0.0.1:50051] [--table auto]\n"
    "                        [--csv tracks.csv] [--jsonl tracks.jsonl] [--svg map.svg] [--mcap run.mcap]\n"
    "                        [--http 127.0.0.1:8080] [--mavlink udp:HOST:PORT --origin LAT,LON,ALT]\n\n"
    "Follows the tracks of sessions of uavtrack_server: a live table on a terminal, track files written as\n"
    "frames arrive, an SVG map, an MCAP recording, a live web map, MAVLink ADSB_VEHICLE traffic. Prints\n"
    "\"subscribed to session ID\" once it misses no frame of it (and \"web map at URL\" with --http); ends\n"
    "when every session was closed (exit 0), on SIGINT/SIGTERM (exit 0, files written), or on a ticket the\n"
    "server refuses at the start (exit 1). Reconnects with back-off (0.5 s, doubling up to --max_backoff)\n"
    "when the server is unavailable, and says so.";

// The outputs the flags ask for, in the order they are handed each frame,
// and the lines to announce once the station runs (where the web map is).
absl::StatusOr<std::vector<std::unique_ptr<client::FrameSink>>> MakeOutputs(bool several,
                                                                            std::vector<std::string>* announcements) {
  std::vector<std::unique_ptr<client::FrameSink>> outputs;
  const std::string table = absl::GetFlag(FLAGS_table);
  if (table != "auto" && table != "on" && table != "off") return absl::InvalidArgumentError("--table: auto, on or off");
  if (table == "on" || (table == "auto" && isatty(STDOUT_FILENO))) outputs.push_back(client::MakeTableOutput(stdout));
  if (!absl::GetFlag(FLAGS_mcap).empty()) outputs.push_back(client::MakeMcapOutput(absl::GetFlag(FLAGS_mcap), several));
  if (!absl::GetFlag(FLAGS_csv).empty()) outputs.push_back(client::MakeCsvOutput(absl::GetFlag(FLAGS_csv), several));
  if (!absl::GetFlag(FLAGS_jsonl).empty()) {
    absl::StatusOr<std::unique_ptr<client::FrameSink>> jsonl = client::MakeJsonlOutput(absl::GetFlag(FLAGS_jsonl));
    if (!jsonl.ok()) return jsonl.status();
    outputs.push_back(*std::move(jsonl));
  }
  if (!absl::GetFlag(FLAGS_svg).empty()) outputs.push_back(client::MakeSvgOutput(absl::GetFlag(FLAGS_svg)));
  absl::StatusOr<std::unique_ptr<client::FrameSink>> mavlink = client::MakeMavlinkOutputFromFlags(
      absl::GetFlag(FLAGS_mavlink), absl::GetFlag(FLAGS_origin), absl::GetFlag(FLAGS_mavlink_system_id),
      absl::GetFlag(FLAGS_mavlink_component_id));
  if (!mavlink.ok()) return mavlink.status();
  if (*mavlink != nullptr) outputs.push_back(*std::move(mavlink));
  if (!absl::GetFlag(FLAGS_http).empty()) {
    client::WebMapOptions web;
    web.address = absl::GetFlag(FLAGS_http);
    web.token = absl::GetFlag(FLAGS_http_token);
    const double trail = absl::GetFlag(FLAGS_trail);
    if (!(trail >= 0.0 && trail <= 3600.0)) return absl::InvalidArgumentError("--trail: seconds in [0, 3600]");
    web.trail = absl::Seconds(trail);
    std::string url;
    absl::StatusOr<std::unique_ptr<client::FrameSink>> map = client::MakeWebMapOutput(web, &url);
    if (!map.ok()) return map.status();
    announcements->push_back("web map at " + url);
    outputs.push_back(*std::move(map));
  } else if (!absl::GetFlag(FLAGS_http_token).empty()) {
    return absl::InvalidArgumentError("--http_token without --http: no web map to guard");
  }
  return outputs;
}

// Waits for SIGINT or SIGTERM (or the SIGTERM the last follower sends
// itself), ticking the station about twice a second and flushing it on
// SIGUSR1.
void RunUntilSignalled(client::GroundStation& station, const sigset_t& signals) {
  const timespec half_second{0, 500'000'000};
  while (true) {
    const int signal = sigtimedwait(&signals, nullptr, &half_second);
    if (signal == SIGUSR1) {
      station.Flush();
    } else if (signal == SIGINT || signal == SIGTERM) {
      return;
    }
    station.Tick(absl::Now());
  }
}

}  // namespace

int main(int argc, char** argv) {
  cli::ParseCommandLine(argc, argv, kUsage);
  const std::vector<std::string> tickets = absl::GetFlag(FLAGS_ticket);
  if (tickets.empty()) return cli::ReportError(absl::InvalidArgumentError("--ticket is required"));
  sigset_t signals;
  sigemptyset(&signals);
  for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&signals, s);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);  // taken by sigtimedwait

  std::vector<std::string> announcements;
  absl::StatusOr<std::vector<std::unique_ptr<client::FrameSink>>> outputs =
      MakeOutputs(tickets.size() > 1, &announcements);
  if (!outputs.ok()) return cli::ReportError(outputs.status());
  client::StationOptions options;
  options.follow.max_backoff = absl::ToChronoMilliseconds(absl::GetFlag(FLAGS_max_backoff));
  options.keep_rows = !absl::GetFlag(FLAGS_svg).empty();  // the map draws every row
  client::GroundStation station(*std::move(outputs), options);
  for (const std::string& line : announcements) station.Announce(line);

  std::vector<absl::Status> results(tickets.size());
  std::vector<std::thread> followers;
  std::atomic<size_t> done{0};
  for (size_t i = 0; i < tickets.size(); ++i) {
    followers.emplace_back([&, i] {
      results[i] = station.Follow(tickets[i]);
      if (++done == tickets.size()) kill(getpid(), SIGTERM);  // ends the wait below
    });
  }
  RunUntilSignalled(station, signals);
  station.Stop();
  for (std::thread& t : followers) t.join();
  const absl::Status closed = station.Close();
  for (const absl::Status& r : results) {
    if (!r.ok()) return cli::ReportError(r);
  }
  if (!closed.ok()) return cli::ReportError(closed);
  return 0;
}

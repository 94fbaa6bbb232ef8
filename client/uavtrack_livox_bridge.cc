// uavtrack_livox_bridge: receives a Livox Mid-360's point-cloud packets over
// UDP (or replays a recorded packet file), cuts them into 100 ms frames,
// takes each frame's ego pose from a TUM file, a fixed pose or a live UDP
// feed, and pushes the scans to a session of uavtrack_server with
// PublishScans. The logic is client/livox_bridge.h; docs/clients.md has
// the flags, docs/formats.md the formats.
#include <pthread.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "client/livox_bridge.h"
#include "lib/cli/command_line.h"
#include "client/connection_flags.h"
#include "client/session_config_flags.h"
#include "lib/client/service_client.h"
#include "lib/client/session_follower.h"
#include "lib/core/status_macros.h"
#include "lib/config/detector_config.h"
#include "lib/io/tum_file.h"

ABSL_FLAG(std::string, listen, "0.0.0.0:56301",
          "UDP host:port to receive point-cloud packets on (the Mid-360 sends from 56300 to host port 56301).");
ABSL_FLAG(std::string, replay_packets, "",
          "Instead of --listen, read datagrams from this recorded packet file, the UDP packets of a pcap / pcapng "
          "capture (tcpdump, Wireshark) or the packages of an LVX2 file (Livox Viewer 2; docs/formats.md), as "
          "fast as the server takes the scans.");
ABSL_FLAG(std::string, record_packets, "", "Also write every datagram received to this packet file.");
ABSL_FLAG(std::string, ticket, "", "Ticket file of an existing session (\"<session_id> <access_token>\").");
ABSL_FLAG(std::string, ticket_out, "",
          "Without --ticket, a session is created; its ticket is written here (mode 0600) for subscribers.");
ABSL_FLAG(std::string, sensor_id, "mid360", "Sensor id of the scans (one detector per id in a session).");
ABSL_FLAG(std::string, pose_tum, "", "TUM pose file (t_s tx ty tz qx qy qz qw), interpolated at each scan's time.");
ABSL_FLAG(std::string, fixed_pose, "",
          "Fixed pose \"x y z qx qy qz qw\" of the sensor in the global frame (metres; the quaternion w last, "
          "as in TUM files; spaces or commas). Default when no pose flag is given: identity.");
ABSL_FLAG(std::string, pose, "",
          "Deprecated, use --fixed_pose: a fixed pose \"x,y,z,qw,qx,qy,qz\" with the quaternion w FIRST. "
          "Still accepted, with a warning.");
ABSL_FLAG(std::string, pose_feed, "",
          "UDP host:port receiving live pose lines \"t_ns x y z qx qy qz qw\" (the quaternion w last, as in TUM "
          "files; docs/formats.md).");
ABSL_FLAG(std::string, pose_udp, "",
          "Deprecated, use --pose_feed: the same feed with lines \"t_ns x y z qw qx qy qz\", the quaternion w "
          "FIRST. Still accepted, with a warning.");
ABSL_FLAG(int, frame_ms, 100, "Frame length, ms: frames are cut at whole multiples of it of the packet timestamps.");
ABSL_FLAG(bool, keep_bad_crc, false,
          "Keep packets whose CRC-32 does not match (counted in bad_crc_kept) instead of dropping them (bad_crc): "
          "for a firmware that leaves the field unfilled.");
ABSL_FLAG(double, max_range_m, uavtrack::livox::kMid360MaxRangeM,
          "Points farther than this from the sensor, metres, are dropped (far_points); the Mid-360's specified "
          "range is 70 m at 80% reflectivity.");
ABSL_FLAG(int64_t, max_clock_gap_s, 10,
          "A frame more than one frame length plus this many seconds after the previous one is a clock jump, "
          "re-based like a jump back (a reboot): its t_ns follows the previous frame's by one frame length.");
ABSL_FLAG(std::string, control_sensor_ip, "",
          "Send the sensor at this IP (port 56100) the command that sets its point-cloud destination to this "
          "host's --listen port and its work mode to SAMPLING, before listening. Default: passive.");
ABSL_FLAG(std::string, control_host_ip, "",
          "The destination IP sent with --control_sensor_ip. Empty: the local address routed to the sensor.");
ABSL_FLAG(int64_t, max_frames, 0, "Stop after this many frames (tests). 0: until SIGINT/SIGTERM or the file's end.");
ABSL_FLAG(int, stats_every, 0, "Print the counters every N frames. 0: only on exit.");

namespace uavtrack {
namespace {

constexpr char kUsage[] =
    "uavtrack_livox_bridge [--listen 0.0.0.0:56301 | --replay_packets FILE] [--server host:port]\n"
    "    [--ticket FILE | --ticket_out FILE]\n"
    "    [--pose_tum FILE | --fixed_pose \"x y z qx qy qz qw\" | --pose_feed host:port]\n\n"
    "Receives a Livox Mid-360's point-cloud packets (data types 1, 2 and 3; IMU packets are skipped), cuts\n"
    "them into frames by their timestamps, and pushes each frame with its ego pose to a uavtrack_server\n"
    "session (PublishScans; the stream is reopened when it ends). Malformed, truncated, wrong-version,\n"
    "bad-CRC (unless --keep_bad_crc), duplicate and out-of-order packets, and packets timestamped 2^63 ns or\n"
    "later, are counted and dropped, as are points beyond --max_range_m. When the sensor's clock goes back (a\n"
    "reboot) or jumps ahead by more than --max_clock_gap_s, the scans' t_ns are re-based to go on one frame\n"
    "after the previous (counted, logged). Counts only the scans the server accepted as accepted. Prints the\n"
    "counters on exit; exits 0 on SIGINT/SIGTERM or the file's end after sending the frame in progress, 1 on a\n"
    "usage or setup error.";

void Log(const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); }

// --fixed_pose, or the deprecated w-first --pose; identity without either.
absl::StatusOr<Pose> FixedPoseFromFlags() {
  const std::string fixed = absl::GetFlag(FLAGS_fixed_pose);
  const std::string legacy = absl::GetFlag(FLAGS_pose);
  if (!fixed.empty()) {
    absl::StatusOr<Pose> pose = io::ParseTumPose(fixed);
    if (!pose.ok()) return absl::InvalidArgumentError(absl::StrCat("--fixed_pose: ", pose.status().message()));
    return pose;
  }
  if (legacy.empty()) return Pose{};
  Log("warning: --pose is deprecated and will be removed: its quaternion is w first (x,y,z,qw,qx,qy,qz). "
      "Use --fixed_pose \"x y z qx qy qz qw\", w last as in TUM files.");
  return livox::ParsePoseFlag(legacy);
}

// --pose_feed, or the deprecated w-first --pose_udp.
absl::StatusOr<std::unique_ptr<livox::PoseSource>> PoseFeedFromFlags() {
  const bool legacy = absl::GetFlag(FLAGS_pose_feed).empty();
  if (legacy) {
    Log("warning: --pose_udp is deprecated and will be removed: its lines put the quaternion w first "
        "(t_ns x y z qw qx qy qz). Use --pose_feed, whose lines are t_ns x y z qx qy qz qw, w last as in TUM files.");
  }
  const std::string address = legacy ? absl::GetFlag(FLAGS_pose_udp) : absl::GetFlag(FLAGS_pose_feed);
  const livox::QuaternionOrder order = legacy ? livox::QuaternionOrder::kWFirst : livox::QuaternionOrder::kWLast;
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<livox::UdpPoseReceiver> receiver,
                            livox::UdpPoseReceiver::Start(address, order));
  Log(absl::StrCat("pose feed on UDP port ", receiver->port()));
  return std::unique_ptr<livox::PoseSource>(std::move(receiver));
}

absl::StatusOr<std::unique_ptr<livox::PoseSource>> PoseSourceFromFlags() {
  const std::string tum = absl::GetFlag(FLAGS_pose_tum);
  const bool fixed = !absl::GetFlag(FLAGS_fixed_pose).empty() || !absl::GetFlag(FLAGS_pose).empty();
  const bool feed = !absl::GetFlag(FLAGS_pose_feed).empty() || !absl::GetFlag(FLAGS_pose_udp).empty();
  if (!absl::GetFlag(FLAGS_fixed_pose).empty() && !absl::GetFlag(FLAGS_pose).empty()) {
    return absl::InvalidArgumentError("give --fixed_pose or the deprecated --pose, not both");
  }
  if (!absl::GetFlag(FLAGS_pose_feed).empty() && !absl::GetFlag(FLAGS_pose_udp).empty()) {
    return absl::InvalidArgumentError("give --pose_feed or the deprecated --pose_udp, not both");
  }
  if (!tum.empty() + fixed + feed > 1) {
    return absl::InvalidArgumentError("give at most one of --pose_tum, --fixed_pose and --pose_feed");
  }
  if (!tum.empty()) return livox::MakeTumPoseSource(tum);
  if (feed) return PoseFeedFromFlags();
  UAVTRACK_ASSIGN_OR_RETURN(const Pose pose, FixedPoseFromFlags());
  return livox::MakeFixedPoseSource(pose);
}

// The session's ticket (--ticket, or a session created from the shared
// session flags) and a channel to the replica that owns it.
absl::StatusOr<std::pair<client::SessionTicket, std::shared_ptr<grpc::Channel>>> SessionFromFlags() {
  if (!absl::GetFlag(FLAGS_ticket).empty()) {
    client::SessionFollower follower(
        absl::GetFlag(FLAGS_ticket), [](const client::SessionTicket& t) { return client::ConnectionFromFlags(&t); },
        Log);
    UAVTRACK_RETURN_IF_ERROR(follower.Open());
    return std::make_pair(follower.ticket(), follower.channel());
  }
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = client::OpenChannel(client::ConnectionFromFlags());
  if (!channel.ok()) return channel.status();
  absl::StatusOr<v1::SessionConfig> config = client::SessionConfigFromFlags();
  if (!config.ok()) return config.status();
  std::unique_ptr<v1::PerceptionService::Stub> stub = v1::PerceptionService::NewStub(*channel);
  absl::StatusOr<client::SessionTicket> ticket = client::CreateSession(*stub, *config);
  if (!ticket.ok()) return ticket.status();
  Log(absl::StrCat("created session ", ticket->session_id));
  if (!absl::GetFlag(FLAGS_ticket_out).empty()) {
    if (absl::Status s = client::WriteTicket(absl::GetFlag(FLAGS_ticket_out), *ticket); !s.ok()) return s;
  }
  return std::make_pair(*ticket, *channel);
}

// The frames, their guards and the clock re-basing (the bridge checks the
// values again).
absl::StatusOr<client::BridgeOptions> BridgeOptionsFromFlags() {
  if (absl::GetFlag(FLAGS_frame_ms) < 1) return absl::InvalidArgumentError("--frame_ms must be >= 1");
  client::BridgeOptions options;
  options.assembler.frame_ns = int64_t{absl::GetFlag(FLAGS_frame_ms)} * 1'000'000;
  options.assembler.max_jump_ns = std::max<int64_t>(options.assembler.max_jump_ns, options.assembler.frame_ns);
  options.assembler.sensor_id = absl::GetFlag(FLAGS_sensor_id);
  options.assembler.keep_bad_crc = absl::GetFlag(FLAGS_keep_bad_crc);
  options.assembler.max_range_m = absl::GetFlag(FLAGS_max_range_m);
  if (!(options.assembler.max_range_m > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("--max_range_m ", options.assembler.max_range_m, ": must be > 0"));
  }
  const int64_t max_clock_gap_s = absl::GetFlag(FLAGS_max_clock_gap_s);
  if (max_clock_gap_s < 0 || max_clock_gap_s > 1'000'000'000) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max_clock_gap_s ", max_clock_gap_s, ": must be between 0 and 1e9"));
  }
  options.clock.max_gap_ns = max_clock_gap_s * 1'000'000'000;
  options.max_frames = absl::GetFlag(FLAGS_max_frames);
  options.stats_every = absl::GetFlag(FLAGS_stats_every);
  return options;
}

int Run() {
  // Signals are taken by one thread with sigwait, never by a handler: every
  // thread started after this (gRPC's, the pose feed's) inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  absl::StatusOr<client::BridgeOptions> options = BridgeOptionsFromFlags();
  if (!options.ok()) return cli::ReportError(options.status());
  absl::StatusOr<std::unique_ptr<livox::PoseSource>> pose = PoseSourceFromFlags();
  if (!pose.ok()) return cli::ReportError(pose.status());

  // Bind before anything talks to the sensor, so its first packets land.
  const std::string replay = absl::GetFlag(FLAGS_replay_packets);
  std::optional<livox::UdpSocket> socket;
  if (replay.empty()) {
    absl::StatusOr<livox::UdpSocket> bound = livox::UdpSocket::Bind(absl::GetFlag(FLAGS_listen));
    if (!bound.ok()) return cli::ReportError(bound.status());
    socket.emplace(*std::move(bound));
    Log(absl::StrCat("listening for Mid-360 packets on UDP port ", socket->port()));
  }

  absl::StatusOr<std::pair<client::SessionTicket, std::shared_ptr<grpc::Channel>>> session = SessionFromFlags();
  if (!session.ok()) return cli::ReportError(session.status());
  const client::SessionTicket& ticket_value = session->first;
  const std::shared_ptr<grpc::Channel>& channel_value = session->second;

  std::optional<livox::PacketFileWriter> recorder;
  if (!absl::GetFlag(FLAGS_record_packets).empty()) {
    absl::StatusOr<livox::PacketFileWriter> opened = livox::PacketFileWriter::Open(absl::GetFlag(FLAGS_record_packets));
    if (!opened.ok()) return cli::ReportError(opened.status());
    recorder.emplace(*std::move(opened));
  }

  if (!absl::GetFlag(FLAGS_control_sensor_ip).empty()) {
    absl::StatusOr<sockaddr_in> sensor =
        livox::ParseHostPort(absl::StrCat(absl::GetFlag(FLAGS_control_sensor_ip), ":", livox::kControlSensorPort));
    if (!sensor.ok()) return cli::ReportError(sensor.status());
    client::ControlOptions control;
    control.sensor = *sensor;
    control.host_ip = absl::GetFlag(FLAGS_control_host_ip);
    control.host_port = static_cast<uint16_t>(socket.has_value() ? socket->port() : livox::kPointCloudHostPort);
    // A sensor that does not answer is not fatal: it may already stream.
    const absl::Status sent = client::SendDestinationCommand(control, Log);
    if (!sent.ok()) Log(absl::StrCat("warning: ", sent.ToString(), "; listening anyway"));
  }

  client::PublishScansSink sink(channel_value, ticket_value, Log);
  absl::StatusOr<std::unique_ptr<client::LivoxBridge>> bridge =
      client::LivoxBridge::Create(*options, pose->get(), &sink, Log, recorder.has_value() ? &*recorder : nullptr);
  if (!bridge.ok()) return cli::ReportError(bridge.status());

  std::atomic<bool> stop{false};
  // Detached: it may still sit in sigwait when the input ends first.
  std::thread([&stop, signals]() mutable {
    int signal = 0;
    sigwait(&signals, &signal);
    Log(signal == SIGINT ? "SIGINT: finishing" : "SIGTERM: finishing");
    stop = true;
  }).detach();

  const absl::Status ran = replay.empty() ? (*bridge)->RunUdp(*socket, stop) : (*bridge)->Replay(replay, stop);
  const absl::Status finished = (*bridge)->Finish();
  if (recorder.has_value()) {
    if (absl::Status s = recorder->Close(); !s.ok()) Log(absl::StrCat("warning: ", s.ToString()));
  }
  std::printf("%s\n", (*bridge)->FormatStats().c_str());
  std::fflush(stdout);
  if (!ran.ok()) return cli::ReportError(ran);
  if (!finished.ok()) Log(absl::StrCat("warning: closing the stream: ", finished.ToString()));
  return 0;
}

}  // namespace
}  // namespace uavtrack

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, uavtrack::kUsage);
  return uavtrack::Run();
}

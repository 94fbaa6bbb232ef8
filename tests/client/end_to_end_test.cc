// The service end to end as separate processes on loopback: the server, a
// ground station subscribed to a session, and a replay of a short recorded
// log into it. What the ground station writes equals what the replay got
// back, row for row, and scores like the tracker run directly.
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <vector>
#include <sstream>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "client/scan_source.h"
#include "lib/client/service_client.h"
#include "lib/io/recorded_log.h"
#include "lib/io/track_file.h"
#include "lib/wire/frame_codec.h"
#include "lib/wire/scan_codec.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/livox/packet_file.h"
#include "lib/sim/scenario_log.h"
#include "lib/sim/scenario_presets.h"
#include "tests/livox/packet_builder.h"
#include "tests/testing/child_process.h"
#include "tests/testing/run_command.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The loopback address a server child serves on, from its first line
// "listening on port N[, advertised as A]"; empty if it printed none.
std::string ServedAddress(testing_util::ChildProcess& server) {
  const std::optional<std::string> line = server.ReadLine();
  constexpr absl::string_view kListening = "listening on port ";
  if (!line.has_value() || !absl::StartsWith(*line, kListening)) return "";
  const std::string port = line->substr(kListening.size());
  return "127.0.0.1:" + port.substr(0, port.find(','));
}

TEST(ClientsEndToEndTest, GroundStationGetsExactlyTheTracksTheReplayGetsBack) {
  const std::string dir = ::testing::TempDir() + "/uavtrack_e2e_" + std::to_string(getpid());
  sim::PresetOptions preset;
  preset.num_scans = 60;
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc4-moderate", preset), 1);
  ASSERT_TRUE(scenario.ok());
  ASSERT_TRUE(sim::RecordScenario(*scenario, dir + "/log", /*overwrite=*/true).ok());

  testing_util::ChildProcess server({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  const std::string address = ServedAddress(server);
  ASSERT_FALSE(address.empty());

  const std::string ticket = dir + "/ticket";
  const auto created = testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + address +
                                                " --create " + ticket + " --preset S1");
  ASSERT_EQ(created.exit_code, 0) << created.output;

  testing_util::ChildProcess station({UAVTRACK_GROUND_STATION_BIN, "--server=" + address, "--ticket=" + ticket,
                                      "--table=off", "--csv=" + dir + "/station.csv", "--svg=" + dir + "/map.svg",
                                      "--jsonl=" + dir + "/station.jsonl"});
  const std::optional<std::string> subscribed = station.ReadLine();
  ASSERT_TRUE(subscribed.has_value()) << station.Stderr();
  EXPECT_THAT(*subscribed, HasSubstr("subscribed to session"));

  const auto replayed = testing_util::RunCommand(std::string(UAVTRACK_REPLAY_BIN) + " --server " + address +
                                                 " --ticket " + ticket + " --log " + dir + "/log --speed 0" +
                                                 " --tracks_out " + dir + "/replay.csv");
  ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
  EXPECT_THAT(replayed.output, HasSubstr("replayed 60 scans"));
  const auto closed =
      testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + address + " --close " + ticket);
  ASSERT_EQ(closed.exit_code, 0) << closed.output;
  EXPECT_EQ(station.Wait(), 0) << station.Stderr();  // the session closed: it ends on its own

  const std::string replay_csv = Slurp(dir + "/replay.csv");
  EXPECT_GT(std::count(replay_csv.begin(), replay_csv.end(), '\n'), 10);  // tracks were compared
  EXPECT_EQ(Slurp(dir + "/station.csv"), replay_csv);
  EXPECT_THAT(Slurp(dir + "/map.svg"), HasSubstr("<svg"));
  EXPECT_THAT(Slurp(dir + "/station.jsonl"), HasSubstr("\"track_id\""));

  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

// The static-scene model is session state: a log replayed through the
// service with the default preset gives uavtrack_track's tracks on the same
// log, byte for byte (both write the tools' track format).
TEST(ClientsEndToEndTest, TheServiceTracksALogAsUavtrackTrackDoesWithTheDefaultPreset) {
  const std::string dir = ::testing::TempDir() + "/uavtrack_e2e_sm_" + std::to_string(getpid());
  sim::PresetOptions preset;
  preset.num_scans = 120;  // past the static-scene model's 5 s warm-up
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc2-crossings", preset), 2);
  ASSERT_TRUE(scenario.ok());
  ASSERT_TRUE(sim::RecordScenario(*scenario, dir + "/log", /*overwrite=*/true).ok());
  testing_util::ChildProcess server({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  const std::string address = ServedAddress(server);
  ASSERT_FALSE(address.empty());

  const auto replayed = testing_util::RunCommand(std::string(UAVTRACK_REPLAY_BIN) + " --server " + address +
                                                 " --log " + dir + "/log --speed 0 --tracks_out " + dir +
                                                 "/replay.csv");
  ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
  const auto tracked = testing_util::RunCommand(std::string(UAVTRACK_TRACK_BIN) + " --log " + dir +
                                                "/log --out " + dir + "/track.csv");
  ASSERT_EQ(tracked.exit_code, 0) << tracked.output;
  const std::string replay_csv = Slurp(dir + "/replay.csv");
  EXPECT_GT(std::count(replay_csv.begin(), replay_csv.end(), '\n'), 50);  // tracks after the warm-up
  EXPECT_EQ(Slurp(dir + "/track.csv"), replay_csv);
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

// The service path of the ROS recordings: the replay streams the scans and
// poses of a ROS 1 bag (python3-rosbag, lz4), a ROS 2 bag in sqlite3 and in
// MCAP and a lone MCAP file of one log to a server and gets back, byte for
// byte, the tracks of the log directory itself. (Mid-360 recordings reach
// the replay as the frames the tools get: ScanSourceTest.)
TEST(ClientsEndToEndTest, EveryRosRecordingReplaysToTheTracksOfItsLogDirectory) {
  const std::string dir = ::testing::TempDir() + "/uavtrack_e2e_rec_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string bag = dir + "/source.bag";
  const auto written = testing_util::RunCommand("/usr/bin/python3 tests/fixtures/ros/write_ros1_bag.py " + bag +
                                                " --compression lz4");
  ASSERT_EQ(written.exit_code, 0) << written.output;
  testing_util::ChildProcess server({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  const std::string address = ServedAddress(server);
  ASSERT_FALSE(address.empty());
  const std::string replay = std::string(UAVTRACK_REPLAY_BIN) + " --server " + address + " --speed 0 --tracks_out ";
  auto tracks_of = [&](const std::string& input, const std::string& name) {
    const auto r = testing_util::RunCommand(replay + dir + "/" + name + " --log " + input);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return Slurp(dir + "/" + name);
  };
  const std::string want = tracks_of("tests/fixtures/ros/source_log", "dir.csv");
  EXPECT_GT(std::count(want.begin(), want.end(), '\n'), 50);
  for (const std::string& input : {bag, std::string("tests/fixtures/ros/ros2_sqlite"),
                                  std::string("tests/fixtures/ros/ros2_mcap"),
                                  std::string("tests/fixtures/ros/points.mcap")}) {
    SCOPED_TRACE(input);
    EXPECT_EQ(tracks_of(input, "rec.csv"), want);
  }
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

// The ego poses of a log, parsed here from the TUM lines ("t x y z qx qy qz
// qw") with strtod, not by lib/io: what a client in another language sends.
std::vector<Pose> RawPoses(const std::string& path) {
  std::vector<Pose> poses;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string v[8];
    for (std::string& f : v) fields >> f;
    Pose pose;
    pose.position = {std::strtod(v[1].c_str(), nullptr), std::strtod(v[2].c_str(), nullptr),
                     std::strtod(v[3].c_str(), nullptr)};
    pose.orientation = Eigen::Quaterniond(std::strtod(v[7].c_str(), nullptr), std::strtod(v[4].c_str(), nullptr),
                                          std::strtod(v[5].c_str(), nullptr), std::strtod(v[6].c_str(), nullptr));
    poses.push_back(pose);
  }
  return poses;
}

// Rewrites a log's poses with every quaternion scaled by `scale` (within
// the 1e-3 tolerance), exactly: 17 significant digits.
void ScaleQuaternions(const std::string& path, double scale) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  in.close();
  std::ofstream out(path, std::ios::trunc);
  for (const std::string& line : lines) {
    if (line.empty() || line[0] == '#') {
      out << line << "\n";
      continue;
    }
    std::istringstream fields(line);
    std::string v[8];
    for (std::string& f : v) fields >> f;
    out << v[0];
    for (int i = 1; i < 8; ++i) {
      const double x = std::strtod(v[i].c_str(), nullptr) * (i >= 4 ? scale : 1.0);
      out << " " << absl::StrFormat("%.17g", x);
    }
    out << "\n";
  }
}

// A client that sends each scan with its pose as the file has it (not
// normalised) gets the tracks uavtrack_track writes for the same log, bit
// for bit: the pose is normalised once, by the detector, on both paths.
TEST(ClientsEndToEndTest, PosesThatAreNotExactlyUnitGiveTheToolsTracksThroughTheService) {
  const std::string dir = ::testing::TempDir() + "/uavtrack_e2e_pose_" + std::to_string(getpid());
  sim::PresetOptions preset;
  preset.num_scans = 80;
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc4-moderate", preset), 3);
  ASSERT_TRUE(scenario.ok());
  ASSERT_TRUE(sim::RecordScenario(*scenario, dir + "/log", /*overwrite=*/true).ok());
  ScaleQuaternions(dir + "/log/" + io::kPosesFile, 1.0 + 4e-4);
  const std::vector<Pose> poses = RawPoses(dir + "/log/" + io::kPosesFile);
  absl::StatusOr<std::unique_ptr<client::ScanSource>> log = client::OpenRecordedLog(dir + "/log");
  ASSERT_TRUE(log.ok()) << log.status();
  ASSERT_EQ((*log)->size(), poses.size());
  ASSERT_NEAR(poses[0].orientation.norm(), 1.0 + 4e-4, 1e-9);
  {
    std::ofstream(dir + "/jpda.txtpb") << "association: ASSOCIATION_JPDA\n";
  }

  testing_util::ChildProcess server({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  const std::string address = ServedAddress(server);
  ASSERT_FALSE(address.empty());
  auto stub = v1::PerceptionService::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  for (const std::string detector : {"S1", "B"}) {
    SCOPED_TRACE(detector);
    v1::SessionConfig config;
    config.mutable_detector()->set_preset(detector);
    config.mutable_tracker()->set_association(v1::ASSOCIATION_JPDA);
    absl::StatusOr<client::SessionTicket> ticket = client::CreateSession(*stub, config);
    ASSERT_TRUE(ticket.ok()) << ticket.status();
    grpc::ClientContext context;
    client::Authorize(context, *ticket);
    auto stream = stub->Process(&context);
    v1::ProcessRequest request;
    request.mutable_session()->set_session_id(ticket->session_id);
    ASSERT_TRUE(stream->Write(request));
    std::vector<TrackEstimate> tracks;
    v1::TrackFrame frame;
    for (size_t i = 0; i < poses.size(); ++i) {
      absl::StatusOr<client::PosedScan> scan = (*log)->Read(i);
      ASSERT_TRUE(scan.ok()) << scan.status();
      *request.mutable_scan() = wire::EncodeScan(scan->scan, poses[i]);
      ASSERT_TRUE(stream->Write(request));
      ASSERT_TRUE(stream->Read(&frame));  // one sensor: each scan's frame at once
      for (const TrackEstimate& t : wire::DecodeTracks(frame)) tracks.push_back(t);
    }
    stream->WritesDone();
    EXPECT_FALSE(stream->Read(&frame));
    ASSERT_TRUE(stream->Finish().ok());
    ASSERT_TRUE(io::WriteTrackFile(dir + "/service.csv", tracks).ok());

    const auto tracked = testing_util::RunCommand(std::string(UAVTRACK_TRACK_BIN) + " --log " + dir + "/log --preset " +
                                                  detector + " --tracker_config " + dir + "/jpda.txtpb --out " + dir +
                                                  "/track.csv");
    ASSERT_EQ(tracked.exit_code, 0) << tracked.output;
    const std::string service_csv = Slurp(dir + "/service.csv");
    EXPECT_GT(std::count(service_csv.begin(), service_csv.end(), '\n'), 20);  // tracks were compared
    EXPECT_EQ(Slurp(dir + "/track.csv"), service_csv);
  }
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

// One ground station, two sessions: one CSV each, named by session.
TEST(ClientsEndToEndTest, GroundStationFollowsSeveralSessions) {
  const std::string dir = ::testing::TempDir() + "/uavtrack_e2e_two_" + std::to_string(getpid());
  sim::PresetOptions preset;
  preset.num_scans = 8;
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc4-moderate", preset), 1);
  ASSERT_TRUE(scenario.ok());
  ASSERT_TRUE(sim::RecordScenario(*scenario, dir + "/log", /*overwrite=*/true).ok());
  testing_util::ChildProcess server({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  const std::string address = ServedAddress(server);
  ASSERT_FALSE(address.empty());
  std::vector<std::string> tickets, ids;
  for (const char* name : {"/one", "/two"}) {
    tickets.push_back(dir + name);
    const auto created = testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + address +
                                                  " --create " + tickets.back());
    ASSERT_EQ(created.exit_code, 0) << created.output;
    ids.push_back(created.output.substr(std::string("created session ").size(),
                                        created.output.find(' ', 16) - std::string("created session ").size()));
  }
  testing_util::ChildProcess station({UAVTRACK_GROUND_STATION_BIN, "--ticket=" + tickets[0] + "," + tickets[1],
                                      "--table=off", "--csv=" + dir + "/station.csv"});
  for (int i = 0; i < 2; ++i) {
    const std::optional<std::string> subscribed = station.ReadLine();
    ASSERT_TRUE(subscribed.has_value()) << station.Stderr();
  }
  for (int i = 0; i < 2; ++i) {
    const auto replayed = testing_util::RunCommand(std::string(UAVTRACK_REPLAY_BIN) + " --ticket " + tickets[i] +
                                                   " --log " + dir + "/log --speed 0 --tracks_out " + dir +
                                                   "/replay" + std::to_string(i) + ".csv");
    ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
    ASSERT_EQ(testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --close " + tickets[i]).exit_code, 0);
  }
  EXPECT_EQ(station.Wait(), 0) << station.Stderr();
  for (int i = 0; i < 2; ++i) {
    SCOPED_TRACE(ids[i]);
    EXPECT_EQ(Slurp(dir + "/station-" + ids[i] + ".csv"), Slurp(dir + "/replay" + std::to_string(i) + ".csv"));
  }
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

// Two replicas: a ticket names the one that owns its session, and the
// clients go there whatever --server says.
TEST(ClientsEndToEndTest, ClientsFollowTheTicketToTheReplicaThatOwnsTheSession) {
  const std::string dir = ::testing::TempDir() + "/uavtrack_e2e_owner_" + std::to_string(getpid());
  sim::PresetOptions preset;
  preset.num_scans = 5;
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc4-moderate", preset), 1);
  ASSERT_TRUE(scenario.ok());
  ASSERT_TRUE(sim::RecordScenario(*scenario, dir + "/log", /*overwrite=*/true).ok());
  std::vector<std::string> addresses;
  std::vector<std::unique_ptr<testing_util::ChildProcess>> replicas;
  for (int i = 0; i < 2; ++i) {
    replicas.push_back(std::make_unique<testing_util::ChildProcess>(
        std::vector<std::string>{UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"}));
    addresses.push_back(ServedAddress(*replicas.back()));
    ASSERT_FALSE(addresses.back().empty());
  }
  const std::string ticket = dir + "/ticket";
  ASSERT_EQ(testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + addresses[0] + " --create " +
                                     ticket).exit_code,
            0);
  const auto replayed = testing_util::RunCommand(std::string(UAVTRACK_REPLAY_BIN) + " --server " + addresses[1] +
                                                 " --ticket " + ticket + " --log " + dir + "/log --speed 0");
  EXPECT_EQ(replayed.exit_code, 0) << replayed.output;
  EXPECT_THAT(replayed.output, HasSubstr("replayed 5 scans"));
  const auto closed = testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + addresses[1] +
                                               " --close " + ticket);
  EXPECT_EQ(closed.exit_code, 0) << closed.output;
}

// The server restarts: the ground station says so, retries with back-off,
// and follows the session written into its ticket file on the new server.
TEST(ClientsEndToEndTest, GroundStationReconnectsWhenTheServerRestarts) {
  const std::string dir = ::testing::TempDir() + "/uavtrack_e2e_restart_" + std::to_string(getpid());
  ASSERT_EQ(testing_util::RunCommand("mkdir -p " + dir).exit_code, 0);
  auto first = std::make_unique<testing_util::ChildProcess>(
      std::vector<std::string>{UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  const std::string address = ServedAddress(*first);
  ASSERT_FALSE(address.empty());
  const std::string ticket = dir + "/ticket";
  const std::string create = std::string(UAVTRACK_SESSION_BIN) + " --server " + address + " --create " + ticket;
  ASSERT_EQ(testing_util::RunCommand(create).exit_code, 0);

  testing_util::ChildProcess station({UAVTRACK_GROUND_STATION_BIN, "--server=" + address, "--ticket=" + ticket,
                                      "--table=off", "--max_backoff=500ms"});
  std::optional<std::string> subscribed = station.ReadLine();
  ASSERT_TRUE(subscribed.has_value()) << station.Stderr();
  const std::string first_session = subscribed->substr(subscribed->rfind(' ') + 1);

  first->Signal(SIGTERM);
  ASSERT_EQ(first->Wait(), 0);
  // A new server on the same port, and a new session in the ticket file.
  testing_util::ChildProcess second({UAVTRACK_SERVER_BIN, "--address=" + address, "--shutdown_grace=1s"});
  ASSERT_TRUE(second.ReadLine().has_value());
  ASSERT_EQ(testing_util::RunCommand(create).exit_code, 0);
  subscribed = station.ReadLine();
  ASSERT_TRUE(subscribed.has_value()) << station.Stderr();
  EXPECT_THAT(*subscribed, HasSubstr("subscribed to session"));
  EXPECT_NE(subscribed->substr(subscribed->rfind(' ') + 1), first_session);
  ASSERT_EQ(testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --close " + ticket).exit_code, 0);
  EXPECT_EQ(station.Wait(), 0);
  const std::string said = station.Stderr();
  EXPECT_THAT(said, HasSubstr("reconnecting in"));
  EXPECT_THAT(said, HasSubstr("(new in " + ticket + ")"));
  second.Signal(SIGTERM);
  EXPECT_EQ(second.Wait(), 0);
}

// The bridge binary: a recorded Mid-360 packet stream into a session, the
// scans' frames to a ground station, and its counters on exit.
TEST(ClientsEndToEndTest, TheLivoxBridgeReplaysARecordedPacketStreamIntoASession) {
  const std::string dir = ::testing::TempDir() + "/uavtrack_e2e_bridge_" + std::to_string(getpid());
  ASSERT_EQ(testing_util::RunCommand("mkdir -p " + dir).exit_code, 0);
  // Three 100 ms frames of simulated points as type-1 packets, recorded.
  sim::PresetOptions preset;
  preset.num_scans = 3;
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc4-moderate", preset), 1);
  ASSERT_TRUE(scenario.ok());
  {
    absl::StatusOr<livox::PacketFileWriter> file = livox::PacketFileWriter::Open(dir + "/packets.bin");
    ASSERT_TRUE(file.ok()) << file.status();
    uint16_t counter = 0;
    for (int k = 0; k < 3; ++k) {
      const sim::SimFrame frame = *scenario->Next();
      std::vector<LidarPoint> points(frame.scan.points.begin(),
                                     frame.scan.points.begin() + std::min<size_t>(960, frame.scan.points.size()));
      for (const auto& packet : livox::testing::PacketsOf(points, int64_t{k} * 100'000'000 + 1'000'000, 1, &counter)) {
        ASSERT_TRUE(file->Write(packet).ok());
      }
    }
    ASSERT_TRUE(file->Close().ok());
  }
  testing_util::ChildProcess server({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  const std::string address = ServedAddress(server);
  ASSERT_FALSE(address.empty());
  const std::string ticket = dir + "/ticket";
  ASSERT_EQ(testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + address + " --create " +
                                     ticket).exit_code,
            0);
  testing_util::ChildProcess station({UAVTRACK_GROUND_STATION_BIN, "--ticket=" + ticket, "--table=off",
                                      "--jsonl=" + dir + "/station.jsonl"});
  ASSERT_TRUE(station.ReadLine().has_value()) << station.Stderr();

  const auto bridged = testing_util::RunCommand(std::string(UAVTRACK_LIVOX_BRIDGE_BIN) + " --ticket " + ticket +
                                                " --replay_packets " + dir + "/packets.bin --fixed_pose '0 0 10 0 0 0 1'");
  EXPECT_EQ(bridged.exit_code, 0) << bridged.output;
  // The last frame is sent when the file ends: all three.
  EXPECT_THAT(bridged.output, HasSubstr("frames_accepted 3 frames_refused 0 frames_lost 0 frames_pending 0"));
  EXPECT_THAT(bridged.output, ::testing::Not(HasSubstr("warning")));  // the stream ended OK
  // The closing report comes once, however often the sink is closed.
  const std::string report = "scans on the last stream";
  const size_t first = bridged.output.find(report);
  EXPECT_NE(first, std::string::npos);
  EXPECT_EQ(bridged.output.find(report, first + 1), std::string::npos) << bridged.output;
  ASSERT_EQ(testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --close " + ticket).exit_code, 0);
  EXPECT_EQ(station.Wait(), 0) << station.Stderr();
  server.Signal(SIGTERM);
  EXPECT_EQ(server.Wait(), 0);
}

TEST(ClientsEndToEndTest, ClientsExplainBadUse) {
  for (const char* bin : {UAVTRACK_REPLAY_BIN, UAVTRACK_SESSION_BIN, UAVTRACK_GROUND_STATION_BIN}) {
    SCOPED_TRACE(bin);
    const auto help = testing_util::RunCommand(std::string(bin) + " --help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_THAT(help.output, HasSubstr("--server"));
  }
  const auto no_log = testing_util::RunCommand(std::string(UAVTRACK_REPLAY_BIN));
  EXPECT_EQ(no_log.exit_code, 1);
  EXPECT_THAT(no_log.output, HasSubstr("--log or --pcd_dir"));
  const auto no_poses = testing_util::RunCommand(std::string(UAVTRACK_REPLAY_BIN) + " --pcd_dir /tmp");
  EXPECT_EQ(no_poses.exit_code, 1);
  EXPECT_THAT(no_poses.output, HasSubstr("--pcd_dir needs one of --poses FILE.tum (a moving sensor) or --fixed_pose"));
  const auto no_ticket = testing_util::RunCommand(std::string(UAVTRACK_GROUND_STATION_BIN));
  EXPECT_EQ(no_ticket.exit_code, 1);
  EXPECT_THAT(no_ticket.output, HasSubstr("--ticket is required"));
  // Nobody listens there: a clear error, not a hang.
  const auto refused = testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) +
                                                " --server 127.0.0.1:1 --list");
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_THAT(refused.output, HasSubstr("ListSessions"));
}

// Each program's --help lists the flags it uses and only those: the ground
// station creates no session, so it has no session-config flag.
TEST(ClientsEndToEndTest, HelpListsTheFlagsEachProgramUses) {
  const std::vector<std::string> connection = {"--server", "--tls_ca", "--tls_cert", "--tls_key", "--tls_server_name"};
  const std::vector<std::string> session_config = {"--preset", "--detector_config", "--tracker_config",
                                                   "--expected_sensors"};
  struct Program {
    std::string binary;
    std::vector<std::string> own;
    bool creates_sessions;
  };
  const std::vector<Program> programs = {
      {UAVTRACK_GROUND_STATION_BIN,
       {"--ticket", "--table", "--csv", "--jsonl", "--svg", "--mcap", "--max_backoff"},
       false},
      {UAVTRACK_REPLAY_BIN, {"--log", "--speed", "--ticket", "--keep_session", "--tracks_out"}, true},
      {UAVTRACK_SESSION_BIN, {"--create", "--close", "--list"}, true},
  };
  for (const Program& program : programs) {
    SCOPED_TRACE(program.binary);
    const auto help = testing_util::RunCommand(program.binary + " --help");
    EXPECT_EQ(help.exit_code, 0);
    for (const std::string& flag : program.own) EXPECT_THAT(help.output, HasSubstr("  " + flag + " (default"));
    for (const std::string& flag : connection) EXPECT_THAT(help.output, HasSubstr("  " + flag + " (default"));
    for (const std::string& flag : session_config) {
      if (program.creates_sessions) {
        EXPECT_THAT(help.output, HasSubstr("  " + flag + " (default"));
      } else {
        EXPECT_THAT(help.output, ::testing::Not(HasSubstr("  " + flag + " (default")));
      }
    }
  }
}

// One quaternion order on every pose flag: --fixed_pose and --pose_feed are
// TUM's, w last; the old w-first --pose and --pose_udp still work for now,
// with a warning.
TEST(ClientsEndToEndTest, FixedPosesAreTumOrderAndTheOldFlagWarns) {
  // Each run stops with exit 1: at a bad flag, or at the missing ticket once
  // the poses are parsed. `warning` is "" when there must be none.
  struct Case {
    std::string flags;
    std::string says;
    std::string warning;
  };
  const std::vector<Case> cases = {
      {"--fixed_pose 1,2,3", "--fixed_pose: pose \"1,2,3\": expected 7 numbers \"x y z qx qy qz qw\"", ""},
      {"--fixed_pose '0 0 10 1 0 0 0.5'", "--fixed_pose", ""},
      {"--fixed_pose '0 0 10 0 0 0 1' --pose 0,0,10,1,0,0,0", "not both", ""},
      {"--pose 0,0,10,1,0,0,0", "/nonexistent/ticket", "warning: --pose is deprecated"},
      {"--fixed_pose '0 0 10 0 0 0 1'", "/nonexistent/ticket", ""},
      // The live feed likewise: --pose_feed lines are w last, --pose_udp's w first.
      {"--pose_udp 127.0.0.1:0", "/nonexistent/ticket", "warning: --pose_udp is deprecated"},
      {"--pose_feed 127.0.0.1:0", "pose feed on UDP port", ""},
      {"--pose_feed 127.0.0.1:0 --pose_udp 127.0.0.1:0", "not both", ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.flags);
    const auto r = testing_util::RunCommand(std::string(UAVTRACK_LIVOX_BRIDGE_BIN) + " --ticket /nonexistent/ticket " +
                                            c.flags);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_THAT(r.output, HasSubstr(c.says));
    if (c.warning.empty()) {
      EXPECT_THAT(r.output, ::testing::Not(HasSubstr("warning")));
    } else {
      EXPECT_THAT(r.output, HasSubstr(c.warning));
    }
  }
}

}  // namespace
}  // namespace uavtrack

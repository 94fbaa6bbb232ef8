// uavtrack_ground_station --mcap as separate processes on loopback: the
// server, the station and a replay of the fixture log. The MCAP file holds
// the frames' detections, tracks and poses, its track entities are the rows
// of the station's CSV, and a station stopped by SIGTERM closes its file;
// client::McapRecordings, what the station records with, in process.
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/mcap_recording.h"
#include "foxglove/FrameTransform.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/track_file.h"
#include "tests/mcap/mcap_test_parser.h"
#include "tests/testing/child_process.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"
#include "tests/viz/track_entities.h"

namespace uavtrack {
namespace {

std::string StationMcapBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::string StationSourceLog() {
  const char* root = std::getenv("UAVTRACK_SOURCE_DIR");
  return std::string(root != nullptr && *root != '\0' ? root : ".") + "/tests/fixtures/ros/source_log";
}

// A server on an ephemeral loopback port, and a session on it.
struct StationMcapService {
  explicit StationMcapService(const std::string& dir)
      : server({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"}), ticket(dir + "/ticket") {
    const std::optional<std::string> line = server.ReadLine();
    constexpr absl::string_view kListening = "listening on port ";
    if (line.has_value() && absl::StartsWith(*line, kListening)) {
      const std::string port = line->substr(kListening.size());
      address = "127.0.0.1:" + port.substr(0, port.find(','));
    }
    created = testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + address + " --create " +
                                       ticket);
  }
  ~StationMcapService() {
    server.Signal(SIGTERM);
    server.Wait();
  }
  testing_util::CommandResult Replay() const {
    return testing_util::RunCommand(std::string(UAVTRACK_REPLAY_BIN) + " --server " + address + " --ticket " +
                                    ticket + " --log " + StationSourceLog() + " --speed 0");
  }
  testing_util::ChildProcess server;
  std::string ticket;
  std::string address;
  testing_util::CommandResult created;
};

TEST(GroundStationMcapTest, RecordsDetectionsTracksAndPosesThatMatchItsCsv) {
  const std::string dir = testing_util::MakeTempDir();
  StationMcapService service(dir);
  ASSERT_EQ(service.created.exit_code, 0) << service.created.output;
  testing_util::ChildProcess station({UAVTRACK_GROUND_STATION_BIN, "--server=" + service.address,
                                      "--ticket=" + service.ticket, "--table=off", "--csv=" + dir + "/station.csv",
                                      "--mcap=" + dir + "/station.mcap"});
  const std::optional<std::string> subscribed = station.ReadLine();
  ASSERT_TRUE(subscribed.has_value()) << station.Stderr();
  const testing_util::CommandResult replayed = service.Replay();
  ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
  ASSERT_EQ(testing_util::RunCommand(std::string(UAVTRACK_SESSION_BIN) + " --server " + service.address +
                                     " --close " + service.ticket).exit_code, 0);
  ASSERT_EQ(station.Wait(), 0) << station.Stderr();

  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(StationMcapBytes(dir + "/station.mcap"));
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_TRUE(parsed->complete);
  EXPECT_EQ(parsed->OnTopic("/uavtrack/points").size(), 0u);  // track frames carry no points
  EXPECT_EQ(parsed->OnTopic("/uavtrack/detections").size(), 60u);
  ASSERT_EQ(parsed->OnTopic("/tf").size(), 60u);
  foxglove::FrameTransform tf;
  ASSERT_TRUE(tf.ParseFromString(parsed->OnTopic("/tf")[0]->data));
  EXPECT_NEAR(tf.translation().z(), 12.036, 1e-3);  // the fixture's first pose
  const absl::StatusOr<std::vector<TrackEstimate>> rows = io::ReadTrackFile(dir + "/station.csv");
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_FALSE(rows->empty());
  viz_testing::ExpectRowsAreTheEntities(*rows, viz_testing::TrackEntitiesOf(*parsed));
}

// SIGTERM while the session is still open: the station exits 0 and its
// MCAP file is complete (Data End, summary, footer), not cut at a chunk.
TEST(GroundStationMcapTest, SigtermClosesTheFile) {
  const std::string dir = testing_util::MakeTempDir();
  StationMcapService service(dir);
  ASSERT_EQ(service.created.exit_code, 0) << service.created.output;
  testing_util::ChildProcess station({UAVTRACK_GROUND_STATION_BIN, "--server=" + service.address,
                                      "--ticket=" + service.ticket, "--table=on", "--mcap=" + dir + "/term.mcap"});
  const std::optional<std::string> subscribed = station.ReadLine();
  ASSERT_TRUE(subscribed.has_value()) << station.Stderr();
  const testing_util::CommandResult replayed = service.Replay();
  ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
  // The table is printed after a frame is recorded: one line of it means
  // the file has frames.
  ASSERT_TRUE(station.ReadLine().has_value()) << station.Stderr();
  station.Signal(SIGTERM);
  ASSERT_EQ(station.Wait(), 0) << station.Stderr();
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(StationMcapBytes(dir + "/term.mcap"));
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_TRUE(parsed->complete);
  EXPECT_GE(parsed->OnTopic("/uavtrack/tracks").size(), 1u);
  EXPECT_EQ(parsed->statistics.message_count, parsed->messages.size());
}

v1::TrackFrame StationTestFrame(int64_t t_ns, const std::string& sensor, double z) {
  v1::TrackFrame frame;
  frame.set_t_ns(t_ns);
  frame.set_sensor_id(sensor);
  frame.mutable_sensor_pose()->set_z(z);
  frame.mutable_sensor_pose()->set_qw(1.0);
  return frame;
}

// Every sensor's frame of an instant once: a repeated frame (a
// resubscription's first) and an older one are skipped, a second sensor's
// frame of the same instant is kept, and a replacing session starts afresh.
TEST(GroundStationMcapTest, RecordingsKeepEachSensorsFrameOfAnInstantOnce) {
  const std::string path = testing_util::MakeTempDir() + "/r.mcap";
  client::McapRecordings recordings;
  for (const auto& [session, frame] : std::vector<std::pair<std::string, v1::TrackFrame>>{
           {"s1", StationTestFrame(100, "a", 1.0)}, {"s1", StationTestFrame(100, "b", 2.0)},
           {"s1", StationTestFrame(100, "a", 3.0)}, {"s1", StationTestFrame(50, "b", 4.0)},
           {"s1", StationTestFrame(200, "a", 5.0)}, {"s2", StationTestFrame(10, "a", 6.0)}}) {
    ASSERT_TRUE(recordings.Record(path, session, frame).ok());
  }
  ASSERT_TRUE(recordings.CloseAll().ok());
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(StationMcapBytes(path));
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  std::vector<std::string> recorded;
  for (const mcap_test::TestMessage* m : parsed->OnTopic("/tf")) {
    foxglove::FrameTransform tf;
    ASSERT_TRUE(tf.ParseFromString(m->data));
    recorded.push_back(absl::StrCat(m->log_time, " ", tf.child_frame_id(), " ", tf.translation().z()));
  }
  EXPECT_THAT(recorded, ::testing::ElementsAre("100 a 1", "100 b 2", "200 a 5", "10 a 6"));
}

TEST(GroundStationMcapTest, AnUnwritablePathIsReportedByEveryRecordAndByCloseAll) {
  client::McapRecordings recordings;
  const absl::Status first = recordings.Record("/nonexistent/dir/x.mcap", "s", StationTestFrame(1, "", 0.0));
  EXPECT_EQ(first.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(first.message()), ::testing::HasSubstr("/nonexistent/dir/x.mcap"));
  EXPECT_EQ(recordings.Record("/nonexistent/dir/x.mcap", "s", StationTestFrame(2, "", 0.0)), first);
  EXPECT_EQ(recordings.CloseAll(), first);
}

TEST(GroundStationMcapTest, HelpDocumentsTheFlag) {
  const testing_util::CommandResult help = testing_util::RunCommand(std::string(UAVTRACK_GROUND_STATION_BIN) +
                                                                    " --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, ::testing::HasSubstr("--mcap"));
  EXPECT_THAT(help.output, ::testing::HasSubstr("Foxglove"));
}

}  // namespace
}  // namespace uavtrack

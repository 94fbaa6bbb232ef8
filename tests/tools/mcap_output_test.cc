// uavtrack_track --mcap as a user runs it on the fixture log: a complete
// MCAP file with the four channels, one message per scan on each, and track
// entities that are the rows of the tracks CSV of the same run.
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "foxglove/PointCloud.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/track_file.h"
#include "tests/mcap/mcap_test_parser.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"
#include "tests/viz/track_entities.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;
using testing_util::RunCommand;

std::string McapToolSourceLog() {
  const char* root = std::getenv("UAVTRACK_SOURCE_DIR");
  return std::string(root != nullptr && *root != '\0' ? root : ".") + "/tests/fixtures/ros/source_log";
}

std::string McapToolFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

TEST(McapOutputTest, HelpDocumentsTheFlag) {
  const auto r = RunCommand(std::string(UAVTRACK_TRACK_BIN) + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--mcap"));
  EXPECT_THAT(r.output, HasSubstr("Foxglove"));
}

TEST(McapOutputTest, TrackToolWritesEveryChannelAndTheTracksOfItsCsv) {
  const std::string dir = testing_util::MakeTempDir();
  const auto r = RunCommand(std::string(UAVTRACK_TRACK_BIN) + " --log " + McapToolSourceLog() + " --mcap " + dir +
                            "/run.mcap --out " + dir + "/tracks.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("MCAP written to " + dir + "/run.mcap: 60 scans"));
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(McapToolFileBytes(dir + "/run.mcap"));
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_TRUE(parsed->complete);
  for (const char* topic : {"/uavtrack/points", "/uavtrack/detections", "/uavtrack/tracks", "/tf"}) {
    EXPECT_EQ(parsed->OnTopic(topic).size(), 60u) << topic;
  }
  foxglove::PointCloud cloud;
  ASSERT_TRUE(cloud.ParseFromString(parsed->OnTopic("/uavtrack/points")[0]->data));
  EXPECT_GT(cloud.data().size(), 0u);

  // Every CSV row is the entity of its id in the update of its time.
  const absl::StatusOr<std::vector<TrackEstimate>> rows = io::ReadTrackFile(dir + "/tracks.csv");
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_FALSE(rows->empty());
  viz_testing::ExpectRowsAreTheEntities(*rows, viz_testing::TrackEntitiesOf(*parsed));
}

TEST(McapOutputTest, AnUnwritablePathIsAnErrorNamingIt) {
  const auto r = RunCommand(std::string(UAVTRACK_TRACK_BIN) + " --log " + McapToolSourceLog() +
                            " --mcap /nonexistent/dir/run.mcap");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("/nonexistent/dir/run.mcap"));
}

}  // namespace
}  // namespace uavtrack

#include "lib/viz/run_recorder.h"

#include <google/protobuf/descriptor.pb.h>

#include <fstream>
#include <sstream>

#include "foxglove/FrameTransform.pb.h"
#include "foxglove/PointCloud.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/mcap/mcap_test_parser.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::viz {
namespace {

using ::testing::ElementsAre;
using ::testing::UnorderedElementsAre;
using testing_util::IsOk;
using testing_util::StatusIs;

std::string RecorderTestBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

TrackEstimate RecorderTestTrack(int64_t id, int64_t t_ns, double x) {
  TrackEstimate track;
  track.track_id = id;
  track.t_ns = t_ns;
  track.status = id == 2 ? TrackStatus::kConfirmed : TrackStatus::kTentative;
  track.position = {x, 2.0 * id, 10.0};
  track.covariance.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * 0.04 * id;
  return track;
}

// Three frames: tracks {1, 2}, then {2, 3} (1 ended), then none (2 and 3
// ended); a scan before each.
std::vector<PerceptionFrame> RecorderTestFrames() {
  std::vector<PerceptionFrame> frames(3);
  for (int i = 0; i < 3; ++i) {
    frames[i].t_ns = 1'000'000'000 + 100'000'000 * i;
    frames[i].sensor_pose.position = {0.0, 0.0, 1.0 + i};
  }
  frames[0].tracks = {RecorderTestTrack(1, frames[0].t_ns, 5.0), RecorderTestTrack(2, frames[0].t_ns, 6.0)};
  frames[1].tracks = {RecorderTestTrack(2, frames[1].t_ns, 6.5), RecorderTestTrack(3, frames[1].t_ns, 7.0)};
  Detection d;
  d.position_global = {6.5, 4.0, 10.0};
  frames[1].detections = {d};
  return frames;
}

absl::StatusOr<mcap_test::ParsedMcap> RecordForTest(const std::string& path) {
  auto recorder = RunRecorder::Open(path);
  if (!recorder.ok()) return recorder.status();
  for (const PerceptionFrame& frame : RecorderTestFrames()) {
    Scan scan;
    scan.t_ns = frame.t_ns;
    scan.points = {{1.0f, 2.0f, 3.0f, 4.0f}};
    if (absl::Status s = (*recorder)->WriteScan(scan); !s.ok()) return s;
    if (absl::Status s = (*recorder)->WriteFrame(frame); !s.ok()) return s;
  }
  if (absl::Status s = (*recorder)->Close(); !s.ok()) return s;
  return mcap_test::ParseMcap(RecorderTestBytes(path));
}

TEST(RunRecorderTest, FourProtobufChannelsOfFoxgloveSchemasWithTheirDescriptors) {
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = RecordForTest(testing_util::MakeTempDir() + "/r.mcap");
  ASSERT_THAT(parsed, IsOk());
  EXPECT_TRUE(parsed->complete);
  std::map<std::string, std::string> schema_of_topic;
  for (const auto& [id, channel] : parsed->channels) {
    EXPECT_EQ(channel.message_encoding, "protobuf") << channel.topic;
    const mcap_test::TestSchema& schema = parsed->schemas.at(channel.schema_id);
    EXPECT_EQ(schema.encoding, "protobuf");
    schema_of_topic[channel.topic] = schema.name;
    google::protobuf::FileDescriptorSet set;
    ASSERT_TRUE(set.ParseFromString(schema.data)) << schema.name;
    bool found = false;
    for (const auto& file : set.file()) {
      for (const auto& message : file.message_type()) found |= file.package() + "." + message.name() == schema.name;
    }
    EXPECT_TRUE(found) << schema.name << " is not in its own descriptor set";
    EXPECT_EQ(parsed->OnTopic(channel.topic).size(), 3u) << channel.topic;
  }
  EXPECT_THAT(schema_of_topic, ElementsAre(::testing::Pair("/tf", "foxglove.FrameTransform"),
                                           ::testing::Pair("/uavtrack/detections", "foxglove.SceneUpdate"),
                                           ::testing::Pair("/uavtrack/points", "foxglove.PointCloud"),
                                           ::testing::Pair("/uavtrack/tracks", "foxglove.SceneUpdate")));
  EXPECT_EQ(parsed->schemas.size(), 3u);  // one SceneUpdate schema for both scene channels
}

TEST(RunRecorderTest, TrackEntitiesDecodeBackToTheInputTracksAndEndedOnesAreDeleted) {
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = RecordForTest(testing_util::MakeTempDir() + "/t.mcap");
  ASSERT_THAT(parsed, IsOk());
  const std::vector<PerceptionFrame> frames = RecorderTestFrames();
  const std::vector<const mcap_test::TestMessage*> messages = parsed->OnTopic(kTracksTopic);
  ASSERT_EQ(messages.size(), 3u);
  std::vector<std::vector<std::string>> deleted;
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(messages[i]->log_time, static_cast<uint64_t>(frames[i].t_ns));
    foxglove::SceneUpdate update;
    ASSERT_TRUE(update.ParseFromString(messages[i]->data));
    ASSERT_EQ(update.entities_size(), static_cast<int>(frames[i].tracks.size()));
    for (int k = 0; k < update.entities_size(); ++k) {
      const TrackEstimate& track = frames[i].tracks[k];
      const foxglove::SceneEntity& e = update.entities(k);
      EXPECT_EQ(e.id(), std::to_string(track.track_id));
      EXPECT_EQ(e.spheres(0).pose().position().x(), track.position.x());
      EXPECT_EQ(e.spheres(0).pose().position().y(), track.position.y());
      EXPECT_NEAR(e.spheres(0).size().x(), 6.0 * std::sqrt(0.04 * track.track_id), 1e-12);
      EXPECT_EQ(e.texts(0).text(), absl::StrCat(track.track_id, " ", TrackStatusName(track.status)));
    }
    deleted.emplace_back();
    for (const auto& d : update.deletions()) deleted.back().push_back(d.id());
  }
  EXPECT_TRUE(deleted[0].empty());
  EXPECT_THAT(deleted[1], ElementsAre("1"));
  EXPECT_THAT(deleted[2], UnorderedElementsAre("2", "3"));
}

TEST(RunRecorderTest, PosesPointsAndDetectionsAreLoggedAtTheirFrameTimes) {
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = RecordForTest(testing_util::MakeTempDir() + "/p.mcap");
  ASSERT_THAT(parsed, IsOk());
  const std::vector<const mcap_test::TestMessage*> tf = parsed->OnTopic(kTransformTopic);
  ASSERT_EQ(tf.size(), 3u);
  foxglove::FrameTransform transform;
  ASSERT_TRUE(transform.ParseFromString(tf[2]->data));
  EXPECT_EQ(transform.translation().z(), 3.0);
  EXPECT_EQ(transform.child_frame_id(), "sensor");
  foxglove::PointCloud cloud;
  ASSERT_TRUE(cloud.ParseFromString(parsed->OnTopic(kPointsTopic)[1]->data));
  EXPECT_EQ(cloud.data().size(), 16u);
  EXPECT_EQ(parsed->OnTopic(kPointsTopic)[1]->log_time, 1'100'000'000u);
  foxglove::SceneUpdate detections;
  ASSERT_TRUE(detections.ParseFromString(parsed->OnTopic(kDetectionsTopic)[1]->data));
  ASSERT_EQ(detections.entities(0).cubes_size(), 1);
  EXPECT_EQ(detections.entities(0).cubes(0).pose().position().x(), 6.5);
}

TEST(RunRecorderTest, RefusesNegativeTimesAndNamesTheFile) {
  const std::string path = testing_util::MakeTempDir() + "/n.mcap";
  auto recorder = RunRecorder::Open(path);
  ASSERT_THAT(recorder, IsOk());
  PerceptionFrame frame;
  frame.t_ns = -5;
  EXPECT_THAT((*recorder)->WriteFrame(frame), StatusIs(absl::StatusCode::kInvalidArgument, path));
  EXPECT_THAT((*recorder)->Close(), IsOk());
  EXPECT_THAT(RunRecorder::Open("/nonexistent/dir/x.mcap"),
              StatusIs(absl::StatusCode::kNotFound, "/nonexistent/dir/x.mcap"));
}

}  // namespace
}  // namespace uavtrack::viz

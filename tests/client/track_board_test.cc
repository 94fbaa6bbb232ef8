#include "client/track_board.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/wire/frame_codec.h"

namespace uavtrack::client {
namespace {

using ::testing::HasSubstr;

v1::TrackFrame FrameAt(int64_t t_ns, std::vector<int64_t> ids) {
  PerceptionFrame frame;
  frame.t_ns = t_ns;
  frame.sensor_pose.position = Eigen::Vector3d(0.0, 2.0, 3.0);  // 1 m per id from the tracks
  for (int64_t id : ids) {
    TrackEstimate t;
    t.track_id = id;
    t.t_ns = t_ns;
    t.status = TrackStatus::kConfirmed;
    t.position = Eigen::Vector3d(1.0 * id, 2.0, 3.0);
    t.velocity = Eigen::Vector3d(3.0, 4.0, 0.0);
    frame.tracks.push_back(t);
  }
  return wire::EncodeFrame(frame);
}

TEST(TrackBoardTest, ABoardKeepingNoRowsStillHasTheLatestTracksAndTheirAges) {
  TrackBoard board(/*keep_rows=*/false);
  EXPECT_TRUE(board.Update("a", FrameAt(1'000'000'000, {1})));
  EXPECT_TRUE(board.Update("a", FrameAt(3'500'000'000, {1, 2})));
  EXPECT_TRUE(board.rows("a").empty());
  EXPECT_EQ(board.sessions(), (std::vector<std::string>{"a"}));
  const std::vector<TrackBoard::LatestTrack> latest = board.Latest("a");
  ASSERT_EQ(latest.size(), 2u);
  EXPECT_EQ(latest[0].estimate.track_id, 1);
  EXPECT_DOUBLE_EQ(latest[0].age_s, 2.5);
  EXPECT_DOUBLE_EQ(latest[1].age_s, 0.0);
}

TEST(TrackBoardTest, KeepsEachSessionsRowsOnceAndTheLatestTracks) {
  TrackBoard board;
  EXPECT_TRUE(board.Update("a", FrameAt(1'000'000'000, {1})));
  EXPECT_TRUE(board.Update("a", FrameAt(3'500'000'000, {1, 2})));
  // The latest frame again (a resubscription) and another sensor's frame of
  // the same instant add nothing.
  EXPECT_FALSE(board.Update("a", FrameAt(3'500'000'000, {1, 2})));
  EXPECT_FALSE(board.Update("a", FrameAt(2'000'000'000, {1})));
  EXPECT_TRUE(board.Update("b", FrameAt(1'000'000'000, {7})));
  ASSERT_EQ(board.rows("a").size(), 3u);
  EXPECT_EQ(board.rows("a")[2].track_id, 2);
  EXPECT_EQ(board.rows("b").size(), 1u);
  EXPECT_TRUE(board.rows("c").empty());
  EXPECT_EQ(board.sessions(), (std::vector<std::string>{"a", "b"}));
  // Track 1 of a: 1 m from the sensor, first seen at 1 s, now 3.5 s: 2.5 s
  // old; track 2, 2 m away, new.
  const std::vector<TrackBoard::LatestTrack> latest = board.Latest("a");
  ASSERT_EQ(latest.size(), 2u);
  EXPECT_EQ(latest[0].estimate.track_id, 1);
  EXPECT_DOUBLE_EQ(latest[0].range_m, 1.0);
  EXPECT_DOUBLE_EQ(latest[0].age_s, 2.5);
  EXPECT_DOUBLE_EQ(latest[1].range_m, 2.0);
  EXPECT_DOUBLE_EQ(latest[1].age_s, 0.0);
  EXPECT_TRUE(board.Latest("c").empty());
}

TEST(TrackBoardTest, JsonLinesHaveOneObjectPerTrack) {
  const std::string lines = TrackBoard::JsonLines("s1", FrameAt(42, {3, 4}));
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 2);
  EXPECT_THAT(lines, HasSubstr("{\"session\":\"s1\",\"t_ns\":42,\"track_id\":3,\"status\":\"confirmed\","
                               "\"position\":[3,2,3],\"velocity\":[3,4,0]}"));
}

}  // namespace
}  // namespace uavtrack::client

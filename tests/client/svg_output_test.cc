// The ground station's SVG map driven in-process: frames into a board and
// the output, a fake clock through Tick's `now`, and the file read back as
// text (tests/testing/svg_reading.h).
#include "client/station/svg_output.h"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/wire/frame_codec.h"
#include "tests/testing/file_text.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/svg_reading.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::client {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing_util::Elements;
using testing_util::FileText;
using testing_util::IsOk;
using testing_util::Pixel;
using testing_util::Polylines;
using testing_util::TextsOfGroup;

// UNIX time, as a live sensor's clock gives it: 2023-11-14 22:13:20 UTC.
constexpr int64_t kBaseNs = 1'700'000'000'000'000'000;

v1::TrackFrame FrameAt(double t_s, const std::string& sensor, const Eigen::Vector2d& at, double yaw_rad,
                       const std::vector<int64_t>& ids) {
  PerceptionFrame frame;
  frame.t_ns = kBaseNs + static_cast<int64_t>(std::llround(t_s * 1e9));
  frame.sensor_id = sensor;
  frame.sensor_pose.position = Eigen::Vector3d(at.x(), at.y(), 10.0);
  frame.sensor_pose.orientation = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
  for (int64_t id : ids) {
    TrackEstimate t;
    t.track_id = id;
    t.t_ns = frame.t_ns;
    t.status = TrackStatus::kConfirmed;
    t.position = Eigen::Vector3d(5.0 * id + t_s, 20.0, 5.0);
    frame.tracks.push_back(t);
  }
  return wire::EncodeFrame(frame);
}

// What the station does with a frame: every output receives it, and those
// the board takes are handed on.
void Feed(FrameSink& sink, TrackBoard& board, const std::string& session, const v1::TrackFrame& frame) {
  EXPECT_THAT(sink.Received(session, frame), IsOk());
  if (board.Update(session, frame)) {
    EXPECT_THAT(sink.Took(session, frame, board), IsOk());
  }
}

absl::Time Clock(double s) { return absl::UnixEpoch() + absl::Seconds(1000) + absl::Seconds(s); }

std::vector<std::string> Names(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename());
  return names;
}

TEST(SvgOutputTest, RewritesTheMapOnTicksAtMostEveryPeriodAndOnlyAfterChanges) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string path = dir + "/map.svg";
  std::unique_ptr<FrameSink> sink = MakeSvgOutput(path);
  TrackBoard board;
  ASSERT_THAT(sink->Tick(board, Clock(0)), IsOk());
  EXPECT_FALSE(std::filesystem::exists(path));  // nothing yet, nothing written

  Feed(*sink, board, "s", FrameAt(0.0, "mid360", {0, 0}, 0, {1}));
  ASSERT_THAT(sink->Tick(board, Clock(0.5)), IsOk());
  const std::string first = FileText(path);
  EXPECT_THAT(first, HasSubstr("</svg>"));
  EXPECT_EQ(Elements(first, "<polygon class=\"heading\"").size(), 1u);

  // A new frame within the period: the map waits.
  Feed(*sink, board, "s", FrameAt(1.0, "mid360", {3, 0}, 0, {1}));
  ASSERT_THAT(sink->Tick(board, Clock(1.5)), IsOk());
  EXPECT_EQ(FileText(path), first);
  // Two seconds after the last write: the new frame is on the map.
  ASSERT_THAT(sink->Tick(board, Clock(2.5)), IsOk());
  const std::string second = FileText(path);
  EXPECT_NE(second, first);
  EXPECT_EQ(Polylines(second, "<polyline class=\"sensor-path\"").at(0).size(), 2u);

  // Nothing new: no rewrite however long it waits.
  std::filesystem::remove(path);
  ASSERT_THAT(sink->Tick(board, Clock(10)), IsOk());
  ASSERT_THAT(sink->Tick(board, Clock(100)), IsOk());
  EXPECT_FALSE(std::filesystem::exists(path));
  // Flush and Close write at once, period or not.
  ASSERT_THAT(sink->Flush(board), IsOk());
  EXPECT_EQ(FileText(path), second);
  Feed(*sink, board, "s", FrameAt(2.0, "mid360", {6, 0}, 0, {1}));
  ASSERT_THAT(sink->Close(board), IsOk());
  EXPECT_EQ(Polylines(FileText(path), "<polyline class=\"sensor-path\"").at(0).size(), 3u);
  EXPECT_EQ(Names(dir), std::vector<std::string>{"map.svg"});  // no temporary file left
}

TEST(SvgOutputTest, DrawsEachSensorsPathOnceWithItsLatestHeadingAndTheTracksMarked) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string path = dir + "/map.svg";
  std::unique_ptr<FrameSink> sink = MakeSvgOutput(path);
  TrackBoard board;
  // Sensor a flies east then north and ends facing north; b hovers facing
  // west. Both see every instant; track 1 lives 3 s, track 2 one frame.
  const std::vector<Eigen::Vector2d> a_path = {{0, 0}, {10, 0}, {10, 10}, {10, 10}};
  for (int i = 0; i < 4; ++i) {
    const double yaw = i < 2 ? 0.0 : M_PI / 2;
    const std::vector<int64_t> ids = i == 1 ? std::vector<int64_t>{1, 2} : std::vector<int64_t>{1};
    Feed(*sink, board, "s", FrameAt(i, "a", a_path[static_cast<size_t>(i)], yaw, ids));
    Feed(*sink, board, "s", FrameAt(i, "b", {-5, 5}, M_PI, ids));
  }
  // A resubscription starts with the latest frames again: no second pose.
  Feed(*sink, board, "s", FrameAt(3, "a", {10, 10}, M_PI / 2, {1}));
  ASSERT_THAT(sink->Flush(board), IsOk());
  const std::string doc = FileText(path);
  testing_util::ExpectWellFormed(doc);

  const std::vector<std::vector<Pixel>> paths = Polylines(doc, "<polyline class=\"sensor-path\"");
  ASSERT_EQ(paths.size(), 1u);     // b stayed on one point
  ASSERT_EQ(paths[0].size(), 3u);  // a's four poses, the last two on one pixel
  const std::vector<std::vector<Pixel>> triangles = Polylines(doc, "<polygon class=\"heading\"");
  ASSERT_EQ(triangles.size(), 2u);
  auto centre = [](const std::vector<Pixel>& t) {
    return Pixel{(t[0].first + t[1].first + t[2].first) / 3, (t[0].second + t[1].second + t[2].second) / 3};
  };
  // a's triangle at its last point, tip up the screen (north); b's tip left (west).
  const Pixel a = centre(triangles[0]);
  EXPECT_NEAR(a.first, paths[0].back().first, 0.02);
  EXPECT_NEAR(a.second, paths[0].back().second, 0.02);
  EXPECT_NEAR(triangles[0][0].first, a.first, 0.02);
  EXPECT_LT(triangles[0][0].second, a.second - 5);
  const Pixel b = centre(triangles[1]);
  EXPECT_LT(triangles[1][0].first, b.first - 5);
  EXPECT_NEAR(triangles[1][0].second, b.second, 0.02);
  // b is 15 m west and 5 m north of a's end.
  const double scale = (paths[0][1].first - paths[0][0].first) / 10.0;
  EXPECT_NEAR(a.first - b.first, 15 * scale, 0.05);
  EXPECT_NEAR(b.second - a.second, 5 * scale, 0.05);  // a further north: higher up
  EXPECT_THAT(TextsOfGroup(doc, "sensors"), ElementsAre("sensor a", "sensor b"));

  // Track 1 in colour with its marks; track 2 faded; times from the first
  // frame, written in UTC.
  const std::vector<std::string> legend = TextsOfGroup(doc, "legend");
  EXPECT_THAT(legend, ::testing::Contains("track 1"));
  EXPECT_THAT(legend, ::testing::Contains("short-lived, &lt; 2 s: 1 track"));
  EXPECT_THAT(legend, ::testing::Contains("0 s = 2023-11-14 22:13:20.0 UTC"));
  EXPECT_EQ(Elements(doc, "<polyline class=\"faded\"").size(), 0u);  // one point: a faded dot
  EXPECT_EQ(Elements(doc, "<circle class=\"faded\"").size(), 1u);
  EXPECT_THAT(TextsOfGroup(doc, "ends"), ElementsAre("2", "1"));
}

TEST(SvgOutputTest, AnUnwritableMapIsAnErrorNamingTheFile) {
  const std::string path = testing_util::MakeTempDir() + "/no/such/dir/map.svg";
  std::unique_ptr<FrameSink> sink = MakeSvgOutput(path);
  TrackBoard board;
  Feed(*sink, board, "s", FrameAt(0, "a", {0, 0}, 0, {1}));
  const absl::Status status = sink->Tick(board, Clock(0));
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(std::string(status.message()), HasSubstr(path));
  EXPECT_FALSE(sink->Close(board).ok());
}

}  // namespace
}  // namespace uavtrack::client

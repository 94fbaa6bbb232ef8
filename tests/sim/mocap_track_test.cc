#include "lib/sim/mocap_track.h"

#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/sim/mocap_data.h"

namespace uavtrack::sim {
namespace {

using ::testing::HasSubstr;

std::string WriteFile(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << content;
  return path;
}

void ExpectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  EXPECT_LT((a - b).norm(), 1e-9) << a.transpose() << " vs " << b.transpose();
}

// Times 0, 100, 300 ns; the repeated and the earlier row are dropped.
MocapTrack Small() {
  const std::string path = WriteFile("small.csv",
                                     "t_ns,x,y,z\n"
                                     "0,0,0,0\n"
                                     "100,1,2,3\n"
                                     "100,9,9,9\n"
                                     "50,9,9,9\n"
                                     "300,3,0,0\n");
  return *MocapTrack::Load(path);
}

TEST(MocapTrackTest, DropsRowsThatAreNotLater) {
  const MocapTrack track = Small();
  EXPECT_EQ(track.num_samples(), 3);
  EXPECT_EQ(track.start_ns(), 0);
  EXPECT_EQ(track.end_ns(), 300);
}

TEST(MocapTrackTest, InterpolatesLinearly) {
  const MocapTrack track = Small();
  ExpectNear(*track.PositionAt(0), {0, 0, 0});
  ExpectNear(*track.PositionAt(50), {0.5, 1, 1.5});
  ExpectNear(*track.PositionAt(100), {1, 2, 3});
  ExpectNear(*track.PositionAt(200), {2, 1, 1.5});
  ExpectNear(*track.PositionAt(300), {3, 0, 0});
  EXPECT_EQ(track.PositionAt(-1).status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(track.PositionAt(301).status().code(), absl::StatusCode::kOutOfRange);
}

TEST(MocapTrackTest, MirroredPlaysBackAndForth) {
  const MocapTrack track = Small();
  ExpectNear(track.PositionAtMirrored(150), *track.PositionAt(150));
  ExpectNear(track.PositionAtMirrored(400), *track.PositionAt(200));
  ExpectNear(track.PositionAtMirrored(600), *track.PositionAt(0));
  ExpectNear(track.PositionAtMirrored(650), *track.PositionAt(50));
  ExpectNear(track.PositionAtMirrored(-50), *track.PositionAt(50));
  ExpectNear(track.PositionAtMirrored(-400), *track.PositionAt(200));
}

TEST(MocapTrackTest, ShiftedMovesInTimeAndSpace) {
  const MocapTrack shifted = Small().Shifted(1000, {10, 0, -1});
  EXPECT_EQ(shifted.start_ns(), 1000);
  EXPECT_EQ(shifted.end_ns(), 1300);
  ExpectNear(*shifted.PositionAt(1050), {10.5, 1, 0.5});
}

TEST(MocapTrackTest, LoadsTheRecordedFlight) {
  const auto track = MocapTrack::Load(MocapPath("holybro_track_1.csv"));
  ASSERT_TRUE(track.ok()) << track.status();
  // data/mocap/README.md: about 6.4k rows over about 69 s.
  EXPECT_GT(track->num_samples(), 6000);
  EXPECT_LE(track->num_samples(), 6427);
  EXPECT_EQ(track->start_ns(), 1690467244314818248);
  EXPECT_NEAR((track->end_ns() - track->start_ns()) * 1e-9, 68.92, 0.01);
  ExpectNear(*track->PositionAt(track->start_ns()),
             {3.3115930557250977, 13.163529396057129, 0.2013048678636551});
}

TEST(MocapTrackTest, AcceptsCrlfAndBlankLines) {
  const auto track =
      MocapTrack::Load(WriteFile("crlf.csv", "t_ns,x,y,z\r\n0,0,0,0\r\n\r\n10,1,1,1\r\n\n"));
  ASSERT_TRUE(track.ok()) << track.status();
  EXPECT_EQ(track->num_samples(), 2);
}

TEST(MocapTrackTest, MissingFileIsNotFound) {
  const std::string path = ::testing::TempDir() + "/no_such_track.csv";
  const auto track = MocapTrack::Load(path);
  EXPECT_EQ(track.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(track.status().message(), HasSubstr(path));
}

TEST(MocapTrackTest, ErrorsNameTheFileAndLine) {
  const std::string header = WriteFile("header.csv", "time,x,y,z\n0,0,0,0\n");
  EXPECT_THAT(MocapTrack::Load(header).status().message(),
              HasSubstr(header + ":1: expected the header t_ns,x,y,z"));

  const std::string fields = WriteFile("fields.csv", "t_ns,x,y,z\n0,0,0,0\n10,1,1\n");
  EXPECT_THAT(MocapTrack::Load(fields).status().message(),
              HasSubstr(fields + ":3: expected 4 comma-separated fields"));

  // The blank line still counts: the bad row is line 4.
  const std::string time = WriteFile("time.csv", "t_ns,x,y,z\n0,0,0,0\n\n1.5e3,1,1,1\n");
  EXPECT_THAT(MocapTrack::Load(time).status().message(),
              HasSubstr(time + ":4: t_ns '1.5e3' is not an integer"));

  const std::string number = WriteFile("number.csv", "t_ns,x,y,z\n0,0,0,0\n10,1,abc,1\n");
  EXPECT_THAT(MocapTrack::Load(number).status().message(),
              HasSubstr(number + ":3: y 'abc' is not a finite number"));

  const std::string nan = WriteFile("nan.csv", "t_ns,x,y,z\n0,0,0,0\n10,1,1,nan\n");
  EXPECT_THAT(MocapTrack::Load(nan).status().message(),
              HasSubstr(nan + ":3: z 'nan' is not a finite number"));

  const std::string one_row = WriteFile("one_row.csv", "t_ns,x,y,z\n0,0,0,0\n0,1,1,1\n");
  EXPECT_THAT(MocapTrack::Load(one_row).status().message(),
              HasSubstr(one_row + ": needs at least two rows"));

  const std::string empty = WriteFile("empty.csv", "");
  EXPECT_THAT(MocapTrack::Load(empty).status().message(), HasSubstr(empty + ":1:"));
}

}  // namespace
}  // namespace uavtrack::sim

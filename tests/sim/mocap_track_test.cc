#include "lib/sim/mocap_track.h"

#include <cstdint>
#include <fstream>
#include <limits>
#include <string>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/sim/mocap_data.h"
#include "tests/testing/eigen_expect.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::sim {
namespace {

using ::testing::HasSubstr;
using testing_util::IsOk;
using testing_util::StatusIs;
using testing_util::ExpectVectorNear;

constexpr int64_t kMaxInt64 = std::numeric_limits<int64_t>::max();
constexpr int64_t kMinInt64 = std::numeric_limits<int64_t>::min();

// `content` as `name` in a directory of this call's own.
std::string WriteFile(const std::string& name, const std::string& content) {
  const std::string path = testing_util::MakeTempDir() + "/" + name;
  std::ofstream(path) << content;
  return path;
}

// Times 0, 100, 300 ns; the repeated row and the comment are skipped.
MocapTrack Small() {
  const std::string path = WriteFile("small.csv",
                                     "# recorded by hand\n"
                                     "t_ns,x,y,z\n"
                                     "0,0,0,0\n"
                                     "100,1,2,3\n"
                                     "100,9,9,9\n"
                                     "# a comment between rows\n"
                                     "300,3,0,0\n");
  const auto track = MocapTrack::Load(path);
  EXPECT_THAT(track, IsOk());
  return *track;
}

TEST(MocapTrackTest, DropsARepeatedTimeKeepingTheFirstRow) {
  const MocapTrack track = Small();
  EXPECT_EQ(track.num_samples(), 3);
  EXPECT_EQ(track.start_ns(), 0);
  EXPECT_EQ(track.end_ns(), 300);
  ExpectVectorNear(*track.PositionAt(100), {1, 2, 3}, 1e-9);
}

TEST(MocapTrackTest, InterpolatesLinearly) {
  const MocapTrack track = Small();
  ExpectVectorNear(*track.PositionAt(0), {0, 0, 0}, 1e-9);
  ExpectVectorNear(*track.PositionAt(50), {0.5, 1, 1.5}, 1e-9);
  ExpectVectorNear(*track.PositionAt(100), {1, 2, 3}, 1e-9);
  ExpectVectorNear(*track.PositionAt(200), {2, 1, 1.5}, 1e-9);
  ExpectVectorNear(*track.PositionAt(300), {3, 0, 0}, 1e-9);
  EXPECT_EQ(track.PositionAt(-1).status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(track.PositionAt(301).status().code(), absl::StatusCode::kOutOfRange);
}

TEST(MocapTrackTest, MirroredPlaysBackAndForth) {
  const MocapTrack track = Small();
  ExpectVectorNear(track.PositionAtMirrored(150), *track.PositionAt(150), 1e-9);
  ExpectVectorNear(track.PositionAtMirrored(400), *track.PositionAt(200), 1e-9);
  ExpectVectorNear(track.PositionAtMirrored(600), *track.PositionAt(0), 1e-9);
  ExpectVectorNear(track.PositionAtMirrored(650), *track.PositionAt(50), 1e-9);
  ExpectVectorNear(track.PositionAtMirrored(-50), *track.PositionAt(50), 1e-9);
  ExpectVectorNear(track.PositionAtMirrored(-400), *track.PositionAt(200), 1e-9);
}

TEST(MocapTrackTest, MirroredIsExactAtTheEndsOfTheInt64Range) {
  // The period is 600 ns. From a track starting at 0: int64 max is 7 ns into
  // a period, int64 min 592 ns (8 ns before the end of one).
  const MocapTrack track = Small();
  ExpectVectorNear(track.PositionAtMirrored(kMaxInt64), *track.PositionAt(7), 1e-9);
  ExpectVectorNear(track.PositionAtMirrored(kMinInt64), *track.PositionAt(8), 1e-9);
  // From a track starting at the recording's 1.69e18 ns, t - start would
  // overflow for int64 min; the answer is 144 ns into a period (and 159 ns
  // for int64 max), by exact arithmetic.
  const int64_t start = 1690467244314818248;
  const auto late = track.StartingAt(start, Eigen::Vector3d::Zero());
  ASSERT_THAT(late, IsOk());
  ExpectVectorNear(late->PositionAtMirrored(kMinInt64), *track.PositionAt(144), 1e-9);
  ExpectVectorNear(late->PositionAtMirrored(kMaxInt64), *track.PositionAt(159), 1e-9);
}

TEST(MocapTrackTest, StartingAtMovesInTimeAndSpace) {
  const auto moved = Small().StartingAt(1000, {10, 0, -1});
  ASSERT_THAT(moved, IsOk());
  EXPECT_EQ(moved->start_ns(), 1000);
  EXPECT_EQ(moved->end_ns(), 1300);
  ExpectVectorNear(*moved->PositionAt(1050), {10.5, 1, 0.5}, 1e-9);
  const auto earlier = Small().StartingAt(kMinInt64, Eigen::Vector3d::Zero());
  ASSERT_THAT(earlier, IsOk());
  EXPECT_EQ(earlier->end_ns(), kMinInt64 + 300);
  // The end would pass int64 max.
  EXPECT_THAT(Small().StartingAt(kMaxInt64 - 299, Eigen::Vector3d::Zero()),
              StatusIs(absl::StatusCode::kInvalidArgument, "past the largest int64 time"));
  EXPECT_THAT(Small().StartingAt(kMaxInt64 - 300, Eigen::Vector3d::Zero()), IsOk());
}

TEST(MocapTrackTest, LoadsTheRecordedFlight) {
  const auto track = MocapTrack::Load(MocapPath("holybro_track_1.csv"));
  ASSERT_TRUE(track.ok()) << track.status();
  // data/mocap/README.md: 6,427 rows over about 69 s, times increasing.
  EXPECT_EQ(track->num_samples(), 6427);
  EXPECT_EQ(track->start_ns(), 1690467244314818248);
  EXPECT_NEAR((track->end_ns() - track->start_ns()) * 1e-9, 68.92, 0.01);
  ExpectVectorNear(*track->PositionAt(track->start_ns()),
             {3.3115930557250977, 13.163529396057129, 0.2013048678636551}, 1e-9);
}

TEST(MocapTrackTest, AcceptsCrlfAndBlankLines) {
  const auto track =
      MocapTrack::Load(WriteFile("crlf.csv", "t_ns,x,y,z\r\n0,0,0,0\r\n\r\n10,1,1,1\r\n\n"));
  ASSERT_TRUE(track.ok()) << track.status();
  EXPECT_EQ(track->num_samples(), 2);
}

TEST(MocapTrackTest, MissingFileIsNotFound) {
  const std::string path = testing_util::MakeTempDir() + "/no_such_track.csv";
  const auto track = MocapTrack::Load(path);
  EXPECT_EQ(track.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(track.status().message(), HasSubstr(path));
}

// The error of loading `content`, which must name the file and then say
// `message`.
void ExpectLoadError(const std::string& content, const std::string& message) {
  const std::string path = WriteFile("track.csv", content);
  EXPECT_THAT(MocapTrack::Load(path),
              StatusIs(absl::StatusCode::kInvalidArgument, absl::StrCat(path, message)));
}

TEST(MocapTrackTest, ErrorsNameTheFileAndLine) {
  ExpectLoadError("time,x,y,z\n0,0,0,0\n", ":1: expected the header 't_ns,x,y,z'");
  ExpectLoadError("", ":1: expected the header 't_ns,x,y,z'");
  ExpectLoadError("t_ns,x,y,z\n0,0,0,0\n10,1,1\n", ":3: expected 4 fields (t_ns,x,y,z), got 3");
  // Blank and comment lines still count: the bad row is line 5.
  ExpectLoadError("t_ns,x,y,z\n0,0,0,0\n\n# note\n1.5e3,1,1,1\n",
                  ":5: t_ns: not an integer: '1.5e3'");
  ExpectLoadError("t_ns,x,y,z\n0,0,0,0\n10,1,abc,1\n", ":3: y: not a number: 'abc'");
  ExpectLoadError("t_ns,x,y,z\n0,0,0,0\n10,1,1,nan\n", ":3: z: not finite: 'nan'");
  ExpectLoadError("t_ns,x,y,z\n0,0,0,0\n0,1,1,1\n", ": needs at least two rows");
}

TEST(MocapTrackTest, ATimeGoingBackIsAnError) {
  // A clock reset: dropping what follows would lose the rest of the flight.
  ExpectLoadError("t_ns,x,y,z\n0,0,0,0\n100,1,2,3\n50,9,9,9\n300,3,0,0\n",
                  ":4: t_ns 50 is before the previous row's 100");
}

TEST(MocapTrackTest, ASpanBeyond2To61NanosecondsIsAnError) {
  const int64_t max_span = int64_t{1} << 61;
  const std::string fits =
      WriteFile("fits.csv", absl::StrCat("t_ns,x,y,z\n", -max_span / 2, ",0,0,0\n",
                                         max_span / 2, ",1,1,1\n"));
  const auto track = MocapTrack::Load(fits);
  ASSERT_THAT(track, IsOk());
  // The 2^62 ns period still fits int64.
  ExpectVectorNear(track->PositionAtMirrored(track->end_ns() + max_span / 4), {0.75, 0.75, 0.75}, 1e-9);

  ExpectLoadError(absl::StrCat("t_ns,x,y,z\n", -max_span / 2, ",0,0,0\n", max_span / 2 + 1,
                               ",1,1,1\n"),
                  ":3: t_ns 1152921504606846977 is more than 2^61 ns");
  // Where t - start itself would overflow.
  ExpectLoadError(absl::StrCat("t_ns,x,y,z\n", kMinInt64, ",0,0,0\n", kMaxInt64, ",1,1,1\n"),
                  ":3: t_ns 9223372036854775807 is more than 2^61 ns");
}

}  // namespace
}  // namespace uavtrack::sim

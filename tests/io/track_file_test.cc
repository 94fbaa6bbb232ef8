#include "lib/io/track_file.h"

#include <cmath>
#include <limits>
#include <utility>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/text_file.h"
#include "tests/testing/double_bits.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::io {
namespace {

using ::testing::HasSubstr;
using testing_util::WriteTempFile;
using testing_util::StatusIs;

TrackEstimate Track(int64_t t_ns, int64_t id, Eigen::Vector3d p, Eigen::Vector3d v, TrackStatus status) {
  TrackEstimate t;
  t.t_ns = t_ns;
  t.track_id = id;
  t.position = p;
  t.velocity = v;
  t.status = status;
  return t;
}

TEST(TrackFileTest, RoundTripsWithinOneNanometre) {
  // Values with many significant digits, one far from the origin, so that a
  // format with too few digits would lose more than 1e-9.
  const std::vector<TrackEstimate> rows = {
      Track(100, 1, {1.0 / 3.0, -2.718281828459045, 12345.678901234567}, {0.1, -0.2, 1e-7},
            TrackStatus::kTentative),
      Track(100, 7, {-99999.123456789012, 0, 3.14159265358979}, {-12.5, 33.333333333333, 0},
            TrackStatus::kConfirmed),
      Track(200, 1, {1e-12, 5.5, -0.0000123456789}, {0, 0, -9.81}, TrackStatus::kDormant),
      Track(1700000000123456789, 42, {1, 2, 3}, {4, 5, 6}, TrackStatus::kConfirmed),
  };
  const std::string path = testing_util::MakeTempDir() + "/tracks.csv";
  ASSERT_TRUE(WriteTrackFile(path, rows).ok());
  EXPECT_THAT(*ReadTextFile(path), ::testing::StartsWith(std::string(kTrackHeader) + "\n"));
  auto back = ReadTrackFile(path);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ((*back)[i].t_ns, rows[i].t_ns);
    EXPECT_EQ((*back)[i].track_id, rows[i].track_id);
    EXPECT_EQ((*back)[i].status, rows[i].status);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR((*back)[i].position[a], rows[i].position[a], 1e-9) << "row " << i << " axis " << a;
      EXPECT_NEAR((*back)[i].velocity[a], rows[i].velocity[a], 1e-9) << "row " << i << " axis " << a;
    }
    // Only the columns are stored: the rest is at its default.
    EXPECT_EQ((*back)[i].hits, 0);
    EXPECT_TRUE((*back)[i].covariance.isZero());
  }
}

TEST(TrackFileTest, FormatsARowAPersonCanRead) {
  EXPECT_EQ(FormatTrackRow(Track(5, 3, {1.5, -2, 0}, {0, 0.25, 0}, TrackStatus::kDormant)),
            "5,3,1.5,-2,0,0,0.25,0,dormant");
}

TEST(TrackFileTest, ReadsCommentsBlankLinesAndSpaces) {
  const std::string path = WriteTempFile("tracks.csv", 
      "# tracker output\n"
      "t_ns,track_id,x,y,z,vx,vy,vz,status\r\n"
      "\n"
      "10,2, 1,2,3,0,0,0, confirmed\r\n");
  auto rows = ReadTrackFile(path);
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_EQ(rows->size(), 1u);
  EXPECT_EQ((*rows)[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ((*rows)[0].status, TrackStatus::kConfirmed);
}

TEST(TrackFileTest, EmptyBodyIsNoTracks) {
  auto rows = ReadTrackFile(WriteTempFile("tracks.csv", "t_ns,track_id,x,y,z,vx,vy,vz,status\n"));
  ASSERT_TRUE(rows.ok()) << rows.status();
  EXPECT_TRUE(rows->empty());
}

TEST(TrackFileTest, ErrorsNameFileAndLine) {
  const std::string h = "t_ns,track_id,x,y,z,vx,vy,vz,status\n";
  const std::string ok = "1,1,0,0,0,0,0,0,confirmed\n";
  const std::pair<std::string, const char*> cases[] = {
      {"", ":1: expected the header 't_ns,track_id,x,y,z,vx,vy,vz,status'"},
      {"t_ns,id,x,y,z,vx,vy,vz,status\n" + ok, ":1: expected the header"},
      {h + "1,1,0,0,0,0,0,confirmed\n", ":2: expected 9 fields, got 8"},
      {h + ok + "1,2,0,0,0,0,0,0,confirmed,x\n", ":3: expected 9 fields, got 10"},
      {h + "1.5,1,0,0,0,0,0,0,confirmed\n", ":2: t_ns: not an integer: '1.5'"},
      {h + "1,a,0,0,0,0,0,0,confirmed\n", ":2: track_id: not an integer: 'a'"},
      {h + "1,1,0,zz,0,0,0,0,confirmed\n", ":2: y: not a number: 'zz'"},
      {h + "1,1,0,0,0,0,0,1e,confirmed\n", ":2: vz: not a number"},
      {h + "1,1,0,0,0,0,0,0,lost\n", ":2: status: expected tentative, confirmed or dormant, got 'lost'"},
      {h + "1,1,0,0,0,0,0,0,Confirmed\n", ":2: status: expected"},
      {h + "1,1,nan,0,0,0,0,0,confirmed\n", ":2: x: not finite"},
      {h + "1,1,0,0,0,0,inf,0,confirmed\n", ":2: vy: not finite"},
      {h + "2,1,0,0,0,0,0,0,confirmed\n" + ok, ":3: t_ns 1 is before the previous row's 2"},
      {h + ok + "1,1,5,0,0,0,0,0,dormant\n", ":3: track 1 appears twice at t_ns 1"},
  };
  for (const auto& [text, message] : cases) {
    const std::string path = WriteTempFile("tracks.csv", text);
    auto rows = ReadTrackFile(path);
    EXPECT_THAT(rows, StatusIs(absl::StatusCode::kInvalidArgument, path + message)) << text;
  }
  // The same id at the next time is a new row, not a duplicate.
  EXPECT_TRUE(ReadTrackFile(WriteTempFile("tracks.csv", h + ok + "2,1,0,0,0,0,0,0,confirmed\n")).ok());
}

TEST(TrackFileTest, MissingFileIsNotFoundAndNamesIt) {
  const std::string path = testing_util::MakeTempDir() + "/absent.csv";
  EXPECT_THAT(ReadTrackFile(path), StatusIs(absl::StatusCode::kNotFound, path));
}

TEST(TrackFileTest, WriterRefusesRowsTheReaderWouldRefuse) {
  const std::string dir = testing_util::MakeTempDir();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const TrackEstimate a = Track(2, 1, {0, 0, 0}, {0, 0, 0}, TrackStatus::kConfirmed);
  const std::pair<std::vector<TrackEstimate>, const char*> cases[] = {
      {{Track(1, 1, {nan, 0, 0}, {0, 0, 0}, TrackStatus::kConfirmed)}, "row 0: track 1: position or velocity"},
      {{a, Track(1, 2, {0, 0, 0}, {0, 0, 0}, TrackStatus::kConfirmed)}, "row 1: t_ns 1 is before"},
      {{a, a}, "row 1: track 1 appears twice at t_ns 2"},
  };
  for (const auto& [rows, message] : cases) {
    const std::string path = dir + "/bad.csv";
    EXPECT_THAT(WriteTrackFile(path, rows), StatusIs(absl::StatusCode::kInvalidArgument, path + ": " + message));
    EXPECT_FALSE(ReadTextFile(path).ok()) << "nothing is written";
  }
}

TEST(TrackFileTest, RoundTripsEveryBit) {
  using testing_util::Bits;
  const std::vector<double> v = testing_util::AwkwardDoubles(3000, 3);
  std::vector<TrackEstimate> rows;
  for (size_t i = 0; i + 6 <= v.size(); i += 6) {
    rows.push_back(Track(static_cast<int64_t>(i), 1, {v[i], v[i + 1], v[i + 2]}, {v[i + 3], v[i + 4], v[i + 5]},
                         TrackStatus::kConfirmed));
  }
  const std::string path = testing_util::MakeTempDir() + "/tracks.csv";
  ASSERT_TRUE(WriteTrackFile(path, rows).ok());
  auto back = ReadTrackFile(path);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(Bits((*back)[r].position[k]), Bits(rows[r].position[k])) << "row " << r;
      ASSERT_EQ(Bits((*back)[r].velocity[k]), Bits(rows[r].velocity[k])) << "row " << r;
    }
  }
}

}  // namespace
}  // namespace uavtrack::io

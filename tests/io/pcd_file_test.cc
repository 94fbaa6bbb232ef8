#include "lib/io/pcd_file.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include <pcl/io/pcd_io.h>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/text_file.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::io {
namespace {

using ::testing::HasSubstr;

Scan SampleScan(bool with_offsets) {
  Scan s;
  for (int i = 0; i < 100; ++i) {
    s.points.push_back({0.5f * i, -0.25f * i, 3.0f + 1e-3f * i, static_cast<float>(i % 256)});
    if (with_offsets) s.time_offset_ns.push_back(static_cast<uint32_t>(i * 1000));
  }
  s.points.push_back({std::numeric_limits<float>::quiet_NaN(), 0, 0, 0});  // kept as is
  if (with_offsets) s.time_offset_ns.push_back(99'999'999);
  return s;
}

void ExpectSamePoints(const Scan& a, const Scan& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    const LidarPoint &p = a.points[i], &q = b.points[i];
    if (std::isnan(p.x)) {
      EXPECT_TRUE(std::isnan(q.x));
      continue;
    }
    EXPECT_EQ(p.x, q.x);
    EXPECT_EQ(p.y, q.y);
    EXPECT_EQ(p.z, q.z);
    EXPECT_EQ(p.intensity, q.intensity);
  }
  EXPECT_EQ(a.time_offset_ns, b.time_offset_ns);
}

TEST(PcdFileTest, RoundTripsPointsExactly) {
  for (bool offsets : {false, true}) {
    const std::string path = testing_util::MakeTempDir() + "/scan.pcd";
    const Scan written = SampleScan(offsets);
    ASSERT_TRUE(WritePcdFile(path, written).ok());
    Scan read;
    ASSERT_TRUE(ReadPcdFile(path, &read).ok());
    ExpectSamePoints(written, read);
  }
}

TEST(PcdFileTest, RoundTripsAnEmptyScan) {
  const std::string path = testing_util::MakeTempDir() + "/empty.pcd";
  ASSERT_TRUE(WritePcdFile(path, Scan{}).ok());
  Scan read;
  read.points.push_back({1, 2, 3, 4});
  ASSERT_TRUE(ReadPcdFile(path, &read).ok());
  EXPECT_TRUE(read.points.empty());
}

TEST(PcdFileTest, ReadsAsciiWithOtherTypesAndNoIntensity) {
  const std::string path = testing_util::MakeTempDir() + "/ascii.pcd";
  std::ofstream(path) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z offset_time\nSIZE 8 8 8 4\n"
                         "TYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                         "POINTS 2\nDATA ascii\n1.5 2.5 -3.5 10\n4 5 6 20\n";
  Scan read;
  ASSERT_TRUE(ReadPcdFile(path, &read).ok());
  ASSERT_EQ(read.points.size(), 2u);
  EXPECT_EQ(read.points[0].x, 1.5f);
  EXPECT_EQ(read.points[0].z, -3.5f);
  EXPECT_EQ(read.points[1].intensity, 0.0f);
  EXPECT_THAT(read.time_offset_ns, ::testing::ElementsAre(10u, 20u));
}

TEST(PcdFileTest, ClearErrorsForBadFiles) {
  const std::string dir = testing_util::MakeTempDir();
  Scan read;
  const absl::Status missing = ReadPcdFile(dir + "/nope.pcd", &read);
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.message(), HasSubstr("nope.pcd"));

  std::ofstream(dir + "/garbage.pcd") << "this is not a point cloud\n";
  const absl::Status garbage = ReadPcdFile(dir + "/garbage.pcd", &read);
  EXPECT_EQ(garbage.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(garbage.message(), HasSubstr("garbage.pcd"));

  std::ofstream(dir + "/noz.pcd") << "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
                                     "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n";
  const absl::Status no_z = ReadPcdFile(dir + "/noz.pcd", &read);
  EXPECT_EQ(no_z.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(no_z.message(), HasSubstr("x, y and z"));
}

TEST(PcdFileTest, RefusesMismatchedOffsets) {
  Scan s = SampleScan(true);
  s.time_offset_ns.pop_back();
  EXPECT_EQ(WritePcdFile(testing_util::MakeTempDir() + "/x.pcd", s).code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace uavtrack::io

namespace uavtrack::io {
namespace {

// Valid files in PCL's three encodings, written by PCL itself.
std::vector<std::string> ValidEncodings(const std::string& dir) {
  const std::string binary = dir + "/binary.pcd";
  EXPECT_TRUE(WritePcdFile(binary, SampleScan(true)).ok());
  pcl::PCLPointCloud2 cloud;
  EXPECT_EQ(pcl::PCDReader().read(binary, cloud), 0);
  const std::string ascii = dir + "/ascii.pcd", compressed = dir + "/compressed.pcd";
  EXPECT_EQ(pcl::PCDWriter().writeASCII(ascii, cloud), 0);
  EXPECT_EQ(pcl::PCDWriter().writeBinaryCompressed(compressed, cloud), 0);
  return {binary, ascii, compressed};
}

TEST(PcdFileTest, ReadsAllThreeEncodings) {
  const Scan expected = SampleScan(true);
  for (const std::string& path : ValidEncodings(testing_util::MakeTempDir())) {
    Scan read;
    ASSERT_TRUE(ReadPcdFile(path, &read).ok()) << path;
    ASSERT_EQ(read.points.size(), expected.points.size()) << path;
    EXPECT_NEAR(read.points[10].x, expected.points[10].x, 1e-6) << path;
    EXPECT_EQ(read.time_offset_ns, expected.time_offset_ns) << path;
  }
}

// The writer is our own: PCL reads what it writes, field for field and bit
// for bit.
TEST(PcdFileTest, PclReadsTheWrittenFileBitForBit) {
  const std::string dir = testing_util::MakeTempDir();
  for (const bool offsets : {false, true}) {
    const Scan scan = SampleScan(offsets);
    const std::string path = dir + (offsets ? "/with.pcd" : "/without.pcd");
    ASSERT_TRUE(WritePcdFile(path, scan).ok());
    pcl::PCLPointCloud2 cloud;
    ASSERT_EQ(pcl::PCDReader().read(path, cloud), 0);
    ASSERT_EQ(cloud.width * cloud.height, scan.points.size());
    ASSERT_EQ(cloud.fields.size(), offsets ? 5u : 4u);
    for (size_t i = 0; i < scan.points.size(); ++i) {
      const uint8_t* row = cloud.data.data() + i * cloud.point_step;
      EXPECT_EQ(std::memcmp(row + cloud.fields[0].offset, &scan.points[i].x, 4), 0) << i;
      EXPECT_EQ(std::memcmp(row + cloud.fields[1].offset, &scan.points[i].y, 4), 0) << i;
      EXPECT_EQ(std::memcmp(row + cloud.fields[2].offset, &scan.points[i].z, 4), 0) << i;
      EXPECT_EQ(std::memcmp(row + cloud.fields[3].offset, &scan.points[i].intensity, 4), 0) << i;
      if (offsets) {
        EXPECT_EQ(std::memcmp(row + cloud.fields[4].offset, &scan.time_offset_ns[i], 4), 0) << i;
      }
    }
  }
}

// The LZF decoder against PCL's encoder, on data with long runs and
// repeats (back references of every length and distance) and on noise.
TEST(PcdFileTest, ReadsWhatPclCompressesBitForBit) {
  const std::string dir = testing_util::MakeTempDir();
  Scan scan;
  uint32_t state = 12345;
  for (int i = 0; i < 20000; ++i) {
    state = state * 1664525u + 1013904223u;
    LidarPoint p;
    p.x = (i / 700) % 2 == 0 ? 1.5f : static_cast<float>(state >> 8) * 1e-4f;  // runs, then noise
    p.y = static_cast<float>(i % 37);
    p.z = static_cast<float>((state >> 4) % 5);
    p.intensity = static_cast<float>(i % 300);
    scan.points.push_back(p);
    scan.time_offset_ns.push_back(static_cast<uint32_t>(i / 10));
  }
  const std::string binary = dir + "/b.pcd", compressed = dir + "/c.pcd";
  ASSERT_TRUE(WritePcdFile(binary, scan).ok());
  pcl::PCLPointCloud2 cloud;
  ASSERT_EQ(pcl::PCDReader().read(binary, cloud), 0);
  ASSERT_EQ(pcl::PCDWriter().writeBinaryCompressed(compressed, cloud), 0);
  Scan read;
  ASSERT_TRUE(ReadPcdFile(compressed, &read).ok());
  ASSERT_EQ(read.points.size(), scan.points.size());
  EXPECT_EQ(std::memcmp(read.points.data(), scan.points.data(), scan.points.size() * sizeof(LidarPoint)), 0);
  EXPECT_EQ(read.time_offset_ns, scan.time_offset_ns);
}

TEST(PcdFileTest, DamagedFilesGiveErrorsNotCrashes) {
  // PCL's own reader segfaults on some malformed headers. Every truncation
  // that removes data must be an error; every byte flip must come back as a
  // status (a crash fails the test), and a flip that still reads must keep
  // the point count.
  const std::string dir = testing_util::MakeTempDir();
  std::mt19937 rng(17);
  const size_t expected_points = SampleScan(true).points.size();
  int truncations = 0, flips_read = 0, flips_refused = 0;
  for (const std::string& valid : ValidEncodings(dir)) {
    const std::string original = *ReadTextFile(valid);
    // Where the point data ends: PCL pads binary files with a trailing
    // page, and a cut there loses nothing.
    const size_t header_end = original.find('\n', original.find("DATA ")) + 1;
    size_t data_end = original.find_last_not_of(" \n\r\t") + 1;  // ascii
    if (valid.find("/binary.pcd") != std::string::npos) {
      data_end = header_end + expected_points * 5 * 4;  // x y z intensity offset_time
    } else if (valid.find("/compressed.pcd") != std::string::npos) {
      uint32_t compressed = 0;
      std::memcpy(&compressed, original.data() + header_end, 4);
      data_end = header_end + 8 + compressed;
    }
    ASSERT_LE(data_end, original.size()) << valid;
    for (int trial = 0; trial < 150; ++trial) {
      std::string damaged = original;
      const bool truncate = trial % 3 == 0;
      if (truncate) {
        damaged.resize(rng() % data_end);
      } else if (trial % 3 == 1) {
        for (int k = 0; k < 3; ++k) damaged[rng() % damaged.size()] = static_cast<char>(rng());
      } else {
        // Damage inside the header, where PCL is fragile.
        const size_t header_end = std::min<size_t>(damaged.find("DATA"), damaged.size());
        damaged[rng() % std::max<size_t>(header_end, 1)] = static_cast<char>(rng() % 128);
      }
      const std::string path = dir + "/damaged.pcd";
      ASSERT_TRUE(WriteTextFileAtomically(path, damaged).ok());
      Scan read;
      const absl::Status s = ReadPcdFile(path, &read);
      if (truncate) {
        EXPECT_FALSE(s.ok()) << valid << " cut to " << damaged.size() << " bytes";
        ++truncations;
      } else if (s.ok()) {
        EXPECT_EQ(read.points.size(), expected_points) << valid;
        ++flips_read;
      } else {
        ++flips_refused;
      }
    }
  }
  EXPECT_EQ(truncations, 150);
  EXPECT_GT(flips_refused, 0);
  EXPECT_GT(flips_read, 0);
}

std::string Header(const std::string& fields, const std::string& size, const std::string& type,
                   const std::string& count, int points, const std::string& data) {
  return absl::StrCat("VERSION 0.7\nFIELDS ", fields, "\nSIZE ", size, "\nTYPE ", type, "\nCOUNT ", count,
                      "\nWIDTH ", points, "\nHEIGHT 1\nPOINTS ", points, "\nDATA ", data, "\n");
}

absl::Status ReadBytes(const std::string& bytes) {
  const std::string path = testing_util::MakeTempDir() + "/f.pcd";
  EXPECT_TRUE(WriteTextFileAtomically(path, bytes).ok());
  Scan read;
  return ReadPcdFile(path, &read);
}

TEST(PcdFileTest, MalformedAsciiBodiesAreErrorsNotZeros) {
  using testing_util::StatusIs;
  const auto bad = absl::StatusCode::kInvalidArgument;
  const std::string xyz = Header("x y z", "4 4 4", "F F F", "1 1 1", 2, "ascii");
  EXPECT_THAT(ReadBytes(xyz + "1 2 3\n4 5 6\n"), testing_util::IsOk());
  EXPECT_THAT(ReadBytes(xyz + "1 2 3\n4 5 abc\n"), StatusIs(bad, "point 1: field 'z': bad value 'abc'"));
  EXPECT_THAT(ReadBytes(xyz + "1 2 3\n4.25 5.25\n"), StatusIs(bad, "point 1: 2 values, expected 3"));
  EXPECT_THAT(ReadBytes(xyz + "1 2 3\n4 5 6 7 8 9\n"), StatusIs(bad, "6 values, expected 3"));
  EXPECT_THAT(ReadBytes(xyz + "1 2 3\n"), StatusIs(bad, "truncated"));
  EXPECT_THAT(ReadBytes(xyz + "1 2 3\n4 5 6\n7 8 9\n"), StatusIs(bad, "more points than POINTS"));
  const std::string with_u8 = Header("x y z intensity", "4 4 4 1", "F F F U", "1 1 1 1", 1, "ascii");
  EXPECT_THAT(ReadBytes(with_u8 + "1 2 3 255\n"), testing_util::IsOk());
  EXPECT_THAT(ReadBytes(with_u8 + "1 2 3 300\n"), StatusIs(bad, "field 'intensity': bad value '300'"));
  EXPECT_THAT(ReadBytes(with_u8 + "1 2 3 -1\n"), StatusIs(bad, "bad value '-1'"));
  // A huge POINTS in a tiny file fails before allocating for it.
  EXPECT_THAT(ReadBytes(Header("x y z", "4 4 4", "F F F", "1 1 1", 134217728, "ascii") + "1 2 3\n"),
              StatusIs(bad, "truncated"));
}

TEST(PcdFileTest, CompressedSizesAreCheckedBeforeDecompressing) {
  using testing_util::StatusIs;
  const auto bad = absl::StatusCode::kInvalidArgument;
  const std::string header = Header("x y z", "4 4 4", "F F F", "1 1 1", 1000, "binary_compressed");
  auto body = [](uint32_t compressed, uint32_t uncompressed, const std::string& data) {
    std::string b(8, '\0');
    std::memcpy(&b[0], &compressed, 4);
    std::memcpy(&b[4], &uncompressed, 4);
    return b + data;
  };
  // A valid 12-byte LZF block while the header promises 1000 points: PCL
  // trusts the header and overflows its buffer.
  EXPECT_THAT(ReadBytes(header + body(13, 12, std::string("\x0b") + std::string(12, 'a'))),
              StatusIs(bad, "does not match POINTS"));
  EXPECT_THAT(ReadBytes(header + body(10, 0xF0000000u, "0123456789")), StatusIs(bad, "does not match POINTS"));
  EXPECT_THAT(ReadBytes(header + body(5000, 12000, "short")), StatusIs(bad, "truncated compressed data"));
  EXPECT_THAT(ReadBytes(header + body(5, 12000, "\x7f\x7f\x7f\x7f\x7f")), StatusIs(bad, "corrupt compressed data"));
}

TEST(PcdFileTest, UsedFieldsMustHaveCountOne) {
  EXPECT_THAT(ReadBytes(Header("x y z", "4 4 4", "F F F", "2 1 1", 1, "ascii") + "1 1 2 3\n"),
              testing_util::StatusIs(absl::StatusCode::kInvalidArgument, "field 'x' must have COUNT 1"));
  // Other fields may be arrays; they are skipped.
  EXPECT_THAT(ReadBytes(Header("x y z rgb", "4 4 4 1", "F F F U", "1 1 1 3", 1, "ascii") + "1 2 3 9 9 9\n"),
              testing_util::IsOk());
}

TEST(PcdFileTest, GarbageThatCrashesPclIsRefused) {
  const std::string path = testing_util::MakeTempDir() + "/garbage.pcd";
  ASSERT_TRUE(WriteTextFileAtomically(path, "this is not a point cloud\n").ok());
  Scan read;
  EXPECT_THAT(ReadPcdFile(path, &read),
              testing_util::StatusIs(absl::StatusCode::kInvalidArgument, "not a readable PCD file"));
}

}  // namespace
}  // namespace uavtrack::io

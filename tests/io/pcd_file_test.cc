#include "lib/io/pcd_file.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include <pcl/io/pcd_io.h>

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

TEST(PcdFileTest, DamagedFilesGiveErrorsNotCrashes) {
  // PCL's own reader segfaults on some malformed headers; every truncation
  // and byte flip here must come back as a status. A crash fails the test.
  const std::string dir = testing_util::MakeTempDir();
  std::mt19937 rng(17);
  int errors = 0, reads = 0;
  for (const std::string& valid : ValidEncodings(dir)) {
    const std::string original = *ReadTextFile(valid);
    for (int trial = 0; trial < 150; ++trial) {
      std::string damaged = original;
      switch (trial % 3) {
        case 0:
          damaged.resize(rng() % damaged.size());
          break;
        case 1:
          for (int k = 0; k < 3; ++k) damaged[rng() % damaged.size()] = static_cast<char>(rng());
          break;
        default: {
          // Damage inside the header, where PCL is fragile.
          const size_t header_end = std::min<size_t>(damaged.find("DATA"), damaged.size());
          damaged[rng() % std::max<size_t>(header_end, 1)] = static_cast<char>(rng() % 128);
        }
      }
      const std::string path = dir + "/damaged.pcd";
      ASSERT_TRUE(WriteTextFileAtomically(path, damaged).ok());
      Scan read;
      ReadPcdFile(path, &read).ok() ? ++reads : ++errors;
    }
  }
  EXPECT_GT(errors, 0);
  EXPECT_EQ(errors + reads, 450);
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

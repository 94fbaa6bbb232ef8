#include "lib/io/detection_file.h"

#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/double_bits.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::io {
namespace {

using ::testing::HasSubstr;

TEST(DetectionFileTest, RoundTrips) {
  Detection d;
  d.t_ns = 1700000000100000000;
  d.sensor_id = "mid360-a";
  d.position_global = {101.123456789, -2.5, 31.75};
  d.position_sensor = {15.1, 3.05, -2.0};
  d.point_count = 2;
  d.extent = {0.2, 0.1, 0.0};
  d.range = d.position_sensor.norm();
  const std::string path = testing_util::MakeTempDir() + "/d.csv";
  ASSERT_TRUE(WriteDetectionFile(path, {d, d}).ok());
  auto back = ReadDetectionFile(path);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), 2u);
  const Detection& r = (*back)[1];
  EXPECT_EQ(r.t_ns, d.t_ns);
  EXPECT_EQ(r.sensor_id, d.sensor_id);
  EXPECT_NEAR((r.position_global - d.position_global).norm(), 0, 1e-6);
  EXPECT_NEAR((r.position_sensor - d.position_sensor).norm(), 0, 1e-7);
  EXPECT_EQ(r.point_count, 2);
  EXPECT_NEAR((r.extent - d.extent).norm(), 0, 1e-9);
  EXPECT_NEAR(r.range, d.range, 1e-7);
}

TEST(DetectionFileTest, RefusesSensorIdsThatWouldBreakTheFormat) {
  Detection d;
  d.sensor_id = "a,b";
  EXPECT_EQ(FormatDetectionRow(d).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(DetectionFileTest, BadRowsNameTheLine) {
  const std::string path = testing_util::MakeTempDir() + "/d.csv";
  std::ofstream(path) << kDetectionHeader << "\n1,s,0,0,0,0,0,0,1.5,0,0,0,0\n";
  auto d = ReadDetectionFile(path);
  EXPECT_THAT(d.status().message(), HasSubstr(path + ":2: points: not a positive integer"));
  for (const char* points : {"1e20", "nan", "inf", "0", "-3"}) {
    std::ofstream(path) << kDetectionHeader << "\n1,s,0,0,0,0,0,0," << points << ",0,0,0,0\n";
    EXPECT_THAT(ReadDetectionFile(path).status().message(), HasSubstr(":2: points: not a positive integer"))
        << points;
  }
  std::ofstream(path) << kDetectionHeader << "\n1,s,nan,0,0,0,0,0,2,0,0,0,0\n";
  EXPECT_THAT(ReadDetectionFile(path).status().message(), HasSubstr(":2: x: not finite"));
}

// Every double of every row reads back to the last bit, subnormals, -0 and
// 1e300 included: a tracker fed the file sees what the detector produced.
TEST(DetectionFileTest, RoundTripsEveryBit) {
  using testing_util::Bits;
  const std::vector<double> v = testing_util::AwkwardDoubles(5000, 2);
  std::vector<Detection> rows;
  for (size_t i = 0; i + 10 <= v.size(); i += 10) {
    Detection d;
    d.t_ns = static_cast<int64_t>(i);
    d.sensor_id = "mid360";
    d.position_global = {v[i], v[i + 1], v[i + 2]};
    d.position_sensor = {v[i + 3], v[i + 4], v[i + 5]};
    d.point_count = static_cast<int>(1 + i);
    d.extent = {v[i + 6], v[i + 7], v[i + 8]};
    d.range = v[i + 9];
    rows.push_back(d);
  }
  const std::string path = testing_util::MakeTempDir() + "/d.csv";
  ASSERT_TRUE(WriteDetectionFile(path, rows).ok());
  auto back = ReadDetectionFile(path);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const Detection& a = (*back)[r];
    const Detection& b = rows[r];
    EXPECT_EQ(a.t_ns, b.t_ns);
    EXPECT_EQ(a.point_count, b.point_count);
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(Bits(a.position_global[k]), Bits(b.position_global[k])) << "row " << r;
      ASSERT_EQ(Bits(a.position_sensor[k]), Bits(b.position_sensor[k])) << "row " << r;
      ASSERT_EQ(Bits(a.extent[k]), Bits(b.extent[k])) << "row " << r;
    }
    ASSERT_EQ(Bits(a.range), Bits(b.range)) << "row " << r;
  }
}

}  // namespace
}  // namespace uavtrack::io

#include "lib/io/detection_file.h"

#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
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

}  // namespace
}  // namespace uavtrack::io

#include "lib/wire/scan_codec.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::wire {
namespace {

using testing_util::StatusIs;

uint32_t Bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

Scan ThreePoints() {
  Scan scan;
  scan.t_ns = 1'700'000'000'123'456'789;
  scan.sensor_id = "mid360-a";
  scan.points = {{1.0f, -2.5f, 3.25f, 0.5f},
                 {std::numeric_limits<float>::quiet_NaN(), 0.0f, -0.0f, 0.0f},
                 {1e-38f, 3.4e38f, -1e-45f, 255.0f}};
  scan.time_offset_ns = {0, 5000, 99'999'995};
  return scan;
}

Pose SomePose() {
  Pose pose;
  pose.position = Eigen::Vector3d(1.5, -2.0, 14.0);
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  return pose;
}

TEST(ScanCodecTest, RoundTripIsBitForBit) {
  const Scan scan = ThreePoints();
  const v1::ScanMessage message = EncodeScan(scan, SomePose());
  EXPECT_EQ(message.xyz().size(), 36u);
  EXPECT_EQ(message.intensity().size(), 12u);
  EXPECT_EQ(message.time_offset_ns().size(), 12u);
  auto decoded = DecodeScan(message);
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  EXPECT_EQ(decoded->scan.t_ns, scan.t_ns);
  EXPECT_EQ(decoded->scan.sensor_id, scan.sensor_id);
  ASSERT_EQ(decoded->scan.points.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(Bits(decoded->scan.points[i].x), Bits(scan.points[i].x)) << i;  // NaN and -0 too
    EXPECT_EQ(Bits(decoded->scan.points[i].y), Bits(scan.points[i].y)) << i;
    EXPECT_EQ(Bits(decoded->scan.points[i].z), Bits(scan.points[i].z)) << i;
    EXPECT_EQ(Bits(decoded->scan.points[i].intensity), Bits(scan.points[i].intensity)) << i;
  }
  EXPECT_EQ(decoded->scan.time_offset_ns, scan.time_offset_ns);
  EXPECT_EQ(decoded->pose.position, SomePose().position);
  EXPECT_EQ(decoded->pose.orientation.coeffs(), SomePose().orientation.coeffs());  // as sent, not renormalised
}

TEST(ScanCodecTest, BytesAreLittleEndianFloat32) {
  Scan scan;
  scan.points = {{1.0f, -2.0f, 0.5f, 0.0f}};
  scan.time_offset_ns = {0x01020304};
  const v1::ScanMessage message = EncodeScan(scan, Pose());
  // 1.0f = 0x3f800000, -2.0f = 0xc0000000, 0.5f = 0x3f000000, low byte first.
  EXPECT_EQ(message.xyz(), std::string("\x00\x00\x80\x3f\x00\x00\x00\xc0\x00\x00\x00\x3f", 12));
  EXPECT_EQ(message.time_offset_ns(), std::string("\x04\x03\x02\x01", 4));
  EXPECT_TRUE(message.intensity().empty());  // every intensity zero: not sent
}

TEST(ScanCodecTest, ANegativeZeroIntensityIsSent) {
  Scan scan;
  scan.points = {{1.0f, 2.0f, 3.0f, -0.0f}};
  const v1::ScanMessage message = EncodeScan(scan, Pose());
  ASSERT_EQ(message.intensity().size(), 4u);
  EXPECT_EQ(Bits(DecodeScan(message)->scan.points[0].intensity), Bits(-0.0f));
}

TEST(ScanCodecTest, OptionalFieldsMayBeOmitted) {
  v1::ScanMessage message = EncodeScan(ThreePoints(), SomePose());
  message.clear_intensity();
  message.clear_time_offset_ns();
  auto decoded = DecodeScan(message);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded->scan.points[0].intensity, 0.0f);
  EXPECT_TRUE(decoded->scan.time_offset_ns.empty());
  v1::ScanMessage empty;
  empty.mutable_pose()->set_qw(1.0);
  auto none = DecodeScan(empty);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->scan.points.empty());
}

TEST(ScanCodecTest, MalformedScansAreInvalidNamingTheField) {
  v1::ScanMessage message = EncodeScan(ThreePoints(), SomePose());
  v1::ScanMessage odd = message;
  odd.mutable_xyz()->push_back('\0');
  EXPECT_THAT(DecodeScan(odd), StatusIs(absl::StatusCode::kInvalidArgument, "xyz has 37 bytes: must be a multiple of 12"));
  v1::ScanMessage short_intensity = message;
  short_intensity.mutable_intensity()->pop_back();
  EXPECT_THAT(DecodeScan(short_intensity), StatusIs(absl::StatusCode::kInvalidArgument, "intensity has 11 bytes"));
  v1::ScanMessage long_offsets = message;
  long_offsets.mutable_time_offset_ns()->append("\0\0\0\0", 4);
  EXPECT_THAT(DecodeScan(long_offsets), StatusIs(absl::StatusCode::kInvalidArgument, "time_offset_ns has 16 bytes"));
  v1::ScanMessage nan_pose = message;
  nan_pose.mutable_pose()->set_y(std::nan(""));
  EXPECT_THAT(DecodeScan(nan_pose), StatusIs(absl::StatusCode::kInvalidArgument, "pose:"));
  v1::ScanMessage long_quaternion = message;
  long_quaternion.mutable_pose()->set_qw(long_quaternion.pose().qw() * 1.1);
  EXPECT_THAT(DecodeScan(long_quaternion), StatusIs(absl::StatusCode::kInvalidArgument, "pose:"));
  v1::ScanMessage no_pose = message;
  no_pose.clear_pose();  // a zero quaternion
  EXPECT_THAT(DecodeScan(no_pose), StatusIs(absl::StatusCode::kInvalidArgument, "pose:"));
}

}  // namespace
}  // namespace uavtrack::wire

#include "lib/livox/packet.h"

#include <cstring>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/core/crc32.h"
#include "lib/livox/crc.h"

namespace uavtrack::livox {
namespace {

using ::testing::HasSubstr;

void Put16(std::vector<uint8_t>& b, size_t at, uint16_t v) {
  b[at] = v & 0xFF;
  b[at + 1] = v >> 8;
}

// A type-1 packet written byte by byte from the tables of
// docs/livox-mid360.md (§2, §3.1),
// not with EncodePacket: the decoder is checked against the spec itself.
std::vector<uint8_t> HandMadeType1() {
  std::vector<uint8_t> b(36 + 2 * 14, 0);
  b[0] = 0;            // version
  Put16(b, 1, 64);     // length
  Put16(b, 3, 4750);   // time_interval
  Put16(b, 5, 2);      // dot_num
  Put16(b, 7, 7);      // udp_cnt
  b[9] = 3;            // frame_cnt
  b[10] = 1;           // data_type
  b[11] = 1;           // time_type PTP
  const uint64_t ts = 0x0102030405060708ull;
  for (int i = 0; i < 8; ++i) b[28 + i] = static_cast<uint8_t>(ts >> (8 * i));
  const int32_t xyz[2][3] = {{1234, -5678, 90}, {-1, 0, 2147483647}};
  for (int p = 0; p < 2; ++p) {
    for (int k = 0; k < 3; ++k) {
      uint32_t v;
      std::memcpy(&v, &xyz[p][k], 4);
      for (int i = 0; i < 4; ++i) b[36 + 14 * p + 4 * k + i] = static_cast<uint8_t>(v >> (8 * i));
    }
    b[36 + 14 * p + 12] = static_cast<uint8_t>(100 + p);  // reflectivity
    b[36 + 14 * p + 13] = static_cast<uint8_t>(p);        // tag
  }
  const uint32_t crc = Crc32(absl::MakeConstSpan(b).subspan(28));
  for (int i = 0; i < 4; ++i) b[24 + i] = static_cast<uint8_t>(crc >> (8 * i));
  return b;
}

TEST(CrcTest, CatalogueCheckValues) {
  const std::string check = "123456789";
  const auto bytes = absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(check.data()), check.size());
  EXPECT_EQ(Crc16CcittFalse(bytes), 0x29B1);
  EXPECT_EQ(Crc32(bytes), 0xCBF43926u);
  EXPECT_EQ(Crc16CcittFalse({}), 0xFFFF);
  EXPECT_EQ(Crc32({}), 0u);
}

TEST(PacketTest, DecodesType1FromTheSpec) {
  const std::vector<uint8_t> b = HandMadeType1();
  absl::StatusOr<DecodedPacket> p = DecodePacket(b);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->header.length, 64);
  EXPECT_EQ(p->header.time_interval, 4750);
  EXPECT_EQ(p->header.dot_num, 2);
  EXPECT_EQ(p->header.udp_cnt, 7);
  EXPECT_EQ(p->header.frame_cnt, 3);
  EXPECT_EQ(p->header.time_type, 1);
  EXPECT_EQ(p->header.timestamp_ns, 0x0102030405060708ull);
  EXPECT_TRUE(p->crc_ok);
  ASSERT_EQ(p->points.size(), 2u);
  EXPECT_FLOAT_EQ(p->points[0].x, 1.234f);
  EXPECT_FLOAT_EQ(p->points[0].y, -5.678f);
  EXPECT_FLOAT_EQ(p->points[0].z, 0.090f);
  EXPECT_EQ(p->points[0].reflectivity, 100);
  EXPECT_EQ(p->points[1].tag, 1);
  EXPECT_FLOAT_EQ(p->points[1].x, -0.001f);
  EXPECT_FLOAT_EQ(p->points[1].z, 2147483.647f);
  EXPECT_TRUE(p->imu.empty());
  // The encoder writes the same bytes.
  PacketHeader h = p->header;
  EXPECT_EQ(EncodePacket(h, p->points), b);
}

TEST(PacketTest, Type2IsCentimetresAnd96PointsAre804Bytes) {
  std::vector<PacketPoint> points(96);
  points[0] = PacketPoint{1.23f, -0.07f, 327.67f, 9, 0};
  PacketHeader h;
  h.data_type = 2;
  const std::vector<uint8_t> b = EncodePacket(h, points);
  EXPECT_EQ(b.size(), 804u);  // docs/livox-mid360.md §2: 36 + 96 x 8
  EXPECT_EQ(b[36], 123);      // x = 123 cm, little-endian i16
  EXPECT_EQ(b[37], 0);
  absl::StatusOr<DecodedPacket> p = DecodePacket(b);
  ASSERT_TRUE(p.ok()) << p.status();
  ASSERT_EQ(p->points.size(), 96u);
  EXPECT_FLOAT_EQ(p->points[0].x, 1.23f);
  EXPECT_FLOAT_EQ(p->points[0].y, -0.07f);
  EXPECT_FLOAT_EQ(p->points[0].z, 327.67f);
  EXPECT_EQ(p->points[0].reflectivity, 9);
}

TEST(PacketTest, Type1Of96PointsIs1380BytesAndType3Is996) {
  std::vector<PacketPoint> points(96, PacketPoint{3.0f, 4.0f, 0.0f, 1, 0});
  PacketHeader h;
  h.data_type = 1;
  EXPECT_EQ(EncodePacket(h, points).size(), 1380u);
  h.data_type = 3;
  const std::vector<uint8_t> b = EncodePacket(h, points);
  EXPECT_EQ(b.size(), 996u);
  absl::StatusOr<DecodedPacket> p = DecodePacket(b);
  ASSERT_TRUE(p.ok()) << p.status();
  // Spherical: depth 5000 mm, theta 90.00 deg, phi 53.13 deg.
  EXPECT_NEAR(p->points[5].x, 3.0f, 1e-3);
  EXPECT_NEAR(p->points[5].y, 4.0f, 1e-3);
  EXPECT_NEAR(p->points[5].z, 0.0f, 1e-3);
}

TEST(PacketTest, ImuPacketIsRecognisedWithItsSamples) {
  ImuSample s;
  s.gyro[2] = 0.5f;
  s.acc[2] = -1.0f;
  PacketHeader h;
  h.data_type = 0;
  const std::vector<uint8_t> b = EncodePacket(h, {}, {s});
  EXPECT_EQ(b.size(), 60u);  // docs/livox-mid360.md §2: 36 + 24
  absl::StatusOr<DecodedPacket> p = DecodePacket(b);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_TRUE(p->points.empty());
  ASSERT_EQ(p->imu.size(), 1u);
  EXPECT_EQ(p->imu[0].gyro[2], 0.5f);
  EXPECT_EQ(p->imu[0].acc[2], -1.0f);
}

TEST(PacketTest, PointTimesAreEvenlySpacedOverTimeIntervalByDotNum) {
  PacketHeader h;
  h.timestamp_ns = 1'000'000;
  h.time_interval = 4800;  // 480 us
  h.dot_num = 96;
  EXPECT_EQ(PointTimeNs(h, 0), 1'000'000u);
  EXPECT_EQ(PointTimeNs(h, 1), 1'005'000u);
  EXPECT_EQ(PointTimeNs(h, 95), 1'475'000u);
}

TEST(PacketTest, CrcMismatchIsReportedNotRefused) {
  std::vector<uint8_t> b = HandMadeType1();
  b[40] ^= 0xFF;  // a point byte
  absl::StatusOr<DecodedPacket> p = DecodePacket(b);
  ASSERT_TRUE(p.ok());
  EXPECT_FALSE(p->crc_ok);
}

TEST(PacketTest, TheLargestTimestampTakenIs2To63Minus1) {
  std::vector<uint8_t> b = HandMadeType1();
  for (int i = 28; i < 35; ++i) b[i] = 0xFF;
  b[35] = 0x7F;
  absl::StatusOr<DecodedPacket> p = DecodePacket(b);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->header.timestamp_ns, kMaxTimestampNs);
  EXPECT_EQ(kMaxTimestampNs, 9223372036854775807u);
  EXPECT_STREQ(PacketFaultName(PacketFault::kTimestampOutOfRange), "timestamp_out_of_range");
}

struct Malformed {
  const char* name;
  std::vector<uint8_t> bytes;
  PacketFault fault;
  const char* message;
};

std::vector<Malformed> MalformedPackets() {
  const std::vector<uint8_t> good = HandMadeType1();
  std::vector<Malformed> cases;
  cases.push_back({"empty", {}, PacketFault::kTooShort, "too short"});
  cases.push_back({"header_cut", std::vector<uint8_t>(good.begin(), good.begin() + 35), PacketFault::kTooShort,
                   "too short"});
  std::vector<uint8_t> b = good;
  b[0] = 1;
  cases.push_back({"version_1", b, PacketFault::kWrongVersion, "wrong version 1"});
  cases.push_back({"truncated", std::vector<uint8_t>(good.begin(), good.end() - 1), PacketFault::kTruncated,
                   "truncated: 63 bytes"});
  b = good;
  b.push_back(0);
  cases.push_back({"trailing_byte", b, PacketFault::kLengthMismatch, "length field 64 but the datagram has 65"});
  b = good;
  Put16(b, 1, 20);
  cases.push_back({"length_below_header", b, PacketFault::kLengthMismatch, "shorter than the 36-byte header"});
  b = good;
  b[10] = 0x11;  // double echo: not for the Mid-360
  cases.push_back({"data_type_0x11", b, PacketFault::kUnknownDataType, "unknown data_type 17"});
  b = good;
  b[10] = 2;  // 2 x 8 bytes != 28
  cases.push_back({"type_changed", b, PacketFault::kDotNumMismatch, "dot_num 2 records of data_type 2"});
  b = good;
  Put16(b, 5, 3);
  cases.push_back({"dot_num_3", b, PacketFault::kDotNumMismatch, "the payload has 28"});
  b = good;
  Put16(b, 5, 0xFFFF);
  cases.push_back({"dot_num_max", b, PacketFault::kDotNumMismatch, "dot_num 65535"});
  b = good;
  b[35] = 0x80;  // the timestamp's top bit: 2^63 + 0x02030405060708 ns
  cases.push_back({"timestamp_2_to_63", b, PacketFault::kTimestampOutOfRange, "timestamp 9223938302607230728 ns"});
  b = good;
  for (int i = 28; i < 36; ++i) b[i] = 0xFF;
  cases.push_back({"timestamp_max", b, PacketFault::kTimestampOutOfRange, "timestamp 18446744073709551615 ns"});
  return cases;
}

TEST(PacketTest, EveryMalformedKindIsRefusedWithItsKindAndReason) {
  for (const Malformed& c : MalformedPackets()) {
    SCOPED_TRACE(c.name);
    PacketFault fault = PacketFault::kNone;
    absl::StatusOr<DecodedPacket> p = DecodePacket(c.bytes, &fault);
    ASSERT_FALSE(p.ok());
    EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(p.status().message()), HasSubstr(c.message));
    EXPECT_EQ(fault, c.fault) << PacketFaultName(fault);
  }
}

TEST(PacketTest, EveryPrefixOfAPacketIsRefusedWithoutCrashing) {
  const std::vector<uint8_t> good = HandMadeType1();
  for (size_t n = 0; n < good.size(); ++n) {
    PacketFault fault;
    EXPECT_FALSE(DecodePacket(absl::MakeConstSpan(good).subspan(0, n), &fault).ok());
    EXPECT_EQ(fault, n < 36 ? PacketFault::kTooShort : PacketFault::kTruncated);
  }
}

}  // namespace
}  // namespace uavtrack::livox

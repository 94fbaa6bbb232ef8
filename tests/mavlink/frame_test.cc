// lib/mavlink/frame.h: the MAVLink 2 header layout, payload truncation, the
// checksum over header, payload and CRC_EXTRA, and the decoder's refusals
// (every single corrupted byte of a frame is caught).
#include "lib/mavlink/frame.h"

#include <vector>

#include "gtest/gtest.h"
#include "lib/mavlink/crc.h"

namespace uavtrack::mavlink {
namespace {

constexpr uint8_t kTestCrcExtra = 0x5A;

std::optional<uint8_t> TestCrcExtra(uint32_t id) {
  return id == 0x123456 ? std::optional<uint8_t>(kTestCrcExtra) : std::nullopt;
}

FrameHeader TestHeader() {
  FrameHeader header;
  header.sequence = 200;
  header.system_id = 7;
  header.component_id = 156;
  header.message_id = 0x123456;
  return header;
}

TEST(MavlinkFrameTest, HeaderLayout) {
  const std::vector<uint8_t> payload = {0x11, 0x22, 0x33};
  const std::vector<uint8_t> frame = EncodeFrame(TestHeader(), payload, kTestCrcExtra);
  ASSERT_EQ(frame.size(), 10u + 3u + 2u);
  EXPECT_EQ(std::vector<uint8_t>(frame.begin(), frame.begin() + 13),
            (std::vector<uint8_t>{0xFD, 3, 0, 0, 200, 7, 156, 0x56, 0x34, 0x12, 0x11, 0x22, 0x33}));
  // The checksum: bytes 1..12, then CRC_EXTRA, little-endian at the end.
  uint16_t crc = Crc16Mcrf4xx(absl::MakeConstSpan(frame).subspan(1, 12));
  crc = Crc16Mcrf4xx(absl::MakeConstSpan(&kTestCrcExtra, 1), crc);
  EXPECT_EQ(frame[13], crc & 0xFF);
  EXPECT_EQ(frame[14], crc >> 8);
}

TEST(MavlinkFrameTest, TrailingZerosAreTruncatedButTheFirstByteIsKept) {
  EXPECT_EQ(EncodeFrame(TestHeader(), std::vector<uint8_t>{1, 0, 2, 0, 0}, kTestCrcExtra)[1], 3);
  const std::vector<uint8_t> zeros = EncodeFrame(TestHeader(), std::vector<uint8_t>(38, 0), kTestCrcExtra);
  EXPECT_EQ(zeros[1], 1);
  EXPECT_EQ(zeros.size(), 13u);
  EXPECT_EQ(zeros[10], 0);
  EXPECT_EQ(EncodeFrame(TestHeader(), std::vector<uint8_t>{0, 0, 9}, kTestCrcExtra)[1], 3);
}

TEST(MavlinkFrameTest, DecodeReturnsWhatWasEncoded) {
  const std::vector<uint8_t> payload = {5, 0, 0, 7, 0, 0};
  const absl::StatusOr<Frame> frame = DecodeFrame(EncodeFrame(TestHeader(), payload, kTestCrcExtra), TestCrcExtra);
  ASSERT_TRUE(frame.ok()) << frame.status();
  EXPECT_EQ(frame->header.sequence, 200);
  EXPECT_EQ(frame->header.system_id, 7);
  EXPECT_EQ(frame->header.component_id, 156);
  EXPECT_EQ(frame->header.message_id, 0x123456u);
  EXPECT_EQ(frame->payload, (std::vector<uint8_t>{5, 0, 0, 7}));
}

TEST(MavlinkFrameTest, DecodeRefusesWhatIsNoFrame) {
  std::vector<uint8_t> frame = EncodeFrame(TestHeader(), std::vector<uint8_t>{1, 2, 3}, kTestCrcExtra);
  EXPECT_EQ(DecodeFrame(std::vector<uint8_t>(frame.begin(), frame.begin() + 11), TestCrcExtra).status().code(),
            absl::StatusCode::kInvalidArgument);
  std::vector<uint8_t> longer = frame;
  longer.push_back(0);
  EXPECT_EQ(DecodeFrame(longer, TestCrcExtra).status().code(), absl::StatusCode::kInvalidArgument);
  std::vector<uint8_t> v1 = frame;
  v1[0] = 0xFE;
  EXPECT_EQ(DecodeFrame(v1, TestCrcExtra).status().code(), absl::StatusCode::kInvalidArgument);
  std::vector<uint8_t> is_signed = frame;
  is_signed[2] = 0x01;
  EXPECT_EQ(DecodeFrame(is_signed, TestCrcExtra).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeFrame(frame, [](uint32_t) { return std::optional<uint8_t>(); }).status().code(),
            absl::StatusCode::kNotFound);
  EXPECT_EQ(DecodeFrame(frame, [](uint32_t) { return std::optional<uint8_t>(kTestCrcExtra + 1); }).status().code(),
            absl::StatusCode::kDataLoss);
}

TEST(MavlinkFrameTest, EveryCorruptedByteIsCaught) {
  const std::vector<uint8_t> frame = EncodeFrame(TestHeader(), std::vector<uint8_t>{9, 8, 7, 6, 5}, kTestCrcExtra);
  for (size_t i = 0; i < frame.size(); ++i) {
    for (uint8_t mask : {0x01, 0x80, 0xFF, 0x5A}) {
      std::vector<uint8_t> bad = frame;
      bad[i] ^= mask;
      EXPECT_FALSE(DecodeFrame(bad, TestCrcExtra).ok()) << "byte " << i << " ^ " << int(mask);
    }
  }
}

}  // namespace
}  // namespace uavtrack::mavlink

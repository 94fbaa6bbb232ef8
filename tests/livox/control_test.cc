#include "lib/livox/control.h"

#include <vector>

#include "gtest/gtest.h"
#include "lib/core/crc32.h"
#include "lib/livox/crc.h"

namespace uavtrack::livox {
namespace {

TEST(ControlTest, DestinationCommandBytesFollowTheNotes) {
  DestinationCommand c;
  c.host_ip = {192, 168, 1, 50};
  c.host_port = 56301;
  c.sensor_port = 56300;
  c.seq_num = 0x01020304;
  const std::vector<uint8_t> b = EncodeDestinationCommand(c);
  // docs/livox-mid360.md §6.1 header, then §6.4 body: key_num 2, rsvd, {0x0006,
  // 8, ip, host port, sensor port}, {0x001A, 1, 0x01}.
  const std::vector<uint8_t> data = {0x02, 0x00, 0x00, 0x00,                          // key_num, rsvd
                                     0x06, 0x00, 0x08, 0x00, 192, 168, 1, 50,         // key 6, len 8, ip
                                     0xED, 0xDB, 0xEC, 0xDB,                          // 56301, 56300 LE
                                     0x1A, 0x00, 0x01, 0x00, 0x01};                   // key 0x1A, len 1, SAMPLING
  ASSERT_EQ(b.size(), 24 + data.size());
  EXPECT_EQ(b[0], 0xAA);                    // sof
  EXPECT_EQ(b[1], 0x00);                    // version
  EXPECT_EQ(b[2] | b[3] << 8, 45);          // length
  EXPECT_EQ(b[4], 0x04);                    // seq_num LE
  EXPECT_EQ(b[7], 0x01);
  EXPECT_EQ(b[8] | b[9] << 8, 0x0100);      // cmd_id
  EXPECT_EQ(b[10], 0);                      // REQ
  EXPECT_EQ(b[11], 0);                      // from the host
  for (int i = 12; i < 18; ++i) EXPECT_EQ(b[i], 0) << i;
  EXPECT_EQ(std::vector<uint8_t>(b.begin() + 24, b.end()), data);
  const uint16_t crc16 = Crc16CcittFalse(absl::MakeConstSpan(b).subspan(0, 18));
  EXPECT_EQ(b[18] | b[19] << 8, crc16);
  const uint32_t crc32 = Crc32(data);
  EXPECT_EQ(static_cast<uint32_t>(b[20] | b[21] << 8 | b[22] << 16) | static_cast<uint32_t>(b[23]) << 24, crc32);
  // And it decodes as what it is.
  absl::StatusOr<ControlFrame> f = DecodeControlFrame(b);
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->cmd_id, kCmdSetParameters);
  EXPECT_EQ(f->seq_num, 0x01020304u);
  EXPECT_EQ(f->data, data);
}

TEST(ControlTest, AFrameWithoutDataHasCrc32Zero) {
  ControlFrame f;
  f.cmd_id = 0x0000;  // discovery
  const std::vector<uint8_t> b = EncodeControlFrame(f);
  ASSERT_EQ(b.size(), 24u);
  for (int i = 20; i < 24; ++i) EXPECT_EQ(b[i], 0);
  EXPECT_TRUE(DecodeControlFrame(b).ok());
}

std::vector<uint8_t> Ack(uint32_t seq, uint8_t ret, uint16_t key) {
  ControlFrame f;
  f.cmd_id = kCmdSetParameters;
  f.cmd_type = 1;
  f.sender_type = 1;
  f.seq_num = seq;
  f.data = {ret, static_cast<uint8_t>(key), static_cast<uint8_t>(key >> 8)};
  return EncodeControlFrame(f);
}

TEST(ControlTest, AcknowledgementsAreChecked) {
  EXPECT_TRUE(CheckSetParametersAck(Ack(7, 0, 0), 7).ok());
  EXPECT_TRUE(CheckSetParametersAck(Ack(0x10007, 0, 0), 7).ok());  // SDK2 echoes 16 bits
  const absl::Status refused = CheckSetParametersAck(Ack(7, 0x22, 0x001A), 7);
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.message().find("read-only (key 0x001a)"), absl::string_view::npos) << refused;
  EXPECT_EQ(CheckSetParametersAck(Ack(8, 0, 0), 7).code(), absl::StatusCode::kInvalidArgument);
  std::vector<uint8_t> bad = Ack(7, 0, 0);
  bad[19] ^= 1;  // header CRC
  EXPECT_EQ(CheckSetParametersAck(bad, 7).code(), absl::StatusCode::kInvalidArgument);
  bad = Ack(7, 0, 0);
  bad[24] ^= 1;  // data CRC
  EXPECT_EQ(CheckSetParametersAck(bad, 7).code(), absl::StatusCode::kInvalidArgument);
  bad = Ack(7, 0, 0);
  bad.pop_back();  // length
  EXPECT_EQ(CheckSetParametersAck(bad, 7).code(), absl::StatusCode::kInvalidArgument);
  DestinationCommand request;
  request.seq_num = 7;
  EXPECT_EQ(CheckSetParametersAck(EncodeDestinationCommand(request), 7).code(),
            absl::StatusCode::kInvalidArgument);  // a request, not an ACK
}

TEST(ControlTest, ParsesIpv4) {
  absl::StatusOr<std::array<uint8_t, 4>> ip = ParseIpv4("192.168.1.105");
  ASSERT_TRUE(ip.ok());
  EXPECT_EQ(*ip, (std::array<uint8_t, 4>{192, 168, 1, 105}));
  EXPECT_FALSE(ParseIpv4("192.168.1").ok());
  EXPECT_FALSE(ParseIpv4("sensor").ok());
}

}  // namespace
}  // namespace uavtrack::livox

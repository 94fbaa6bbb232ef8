// The Mid-360's control protocol (docs/livox-mid360.md §6), only as far as the
// optional active mode needs it: one "set parameters" request (cmd 0x0100) that
// sets the point-cloud destination (key 0x0006) and the work mode (key 0x001A,
// SAMPLING), and the reading of its acknowledgement. Discovery, status push and
// every other command are left out: the bridge is a passive receiver.
#ifndef UAVTRACK_LIVOX_CONTROL_H_
#define UAVTRACK_LIVOX_CONTROL_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::livox {

// docs/livox-mid360.md §6.1: 24-byte header, sof 0xAA, version 0, at most 1400 bytes.
inline constexpr size_t kControlHeaderSize = 24;
inline constexpr uint8_t kControlSof = 0xAA;
inline constexpr size_t kControlMaxLength = 1400;
// docs/livox-mid360.md §6.2, §6.4.
inline constexpr uint16_t kCmdSetParameters = 0x0100;
inline constexpr uint16_t kKeyPointCloudHostIpCfg = 0x0006;
inline constexpr uint16_t kKeyWorkTargetMode = 0x001A;
inline constexpr uint8_t kWorkModeSampling = 0x01;

struct ControlFrame {
  uint16_t cmd_id = 0;
  uint8_t cmd_type = 0;     // 0 request, 1 acknowledgement
  uint8_t sender_type = 0;  // 0 host, 1 LiDAR
  uint32_t seq_num = 0;
  std::vector<uint8_t> data;
};

// A whole frame: header with length, CRC-16/CCITT-FALSE over bytes 0-17 and
// CRC-32 over the data (0 when there is none), docs/livox-mid360.md §6.1, §7.
std::vector<uint8_t> EncodeControlFrame(const ControlFrame& frame);

// InvalidArgument for a frame shorter than its header, a wrong sof or
// version, a length field that is not the datagram's size, or a CRC
// mismatch (SDK2 rejects those too, docs/livox-mid360.md §6.1).
absl::StatusOr<ControlFrame> DecodeControlFrame(absl::Span<const uint8_t> datagram);

struct DestinationCommand {
  std::array<uint8_t, 4> host_ip{};  // where the sensor should send, dotted order (byte 0 first)
  uint16_t host_port = 56301;        // docs/livox-mid360.md §1.1 default
  uint16_t sensor_port = 56300;      // the sensor's source port
  uint8_t work_mode = kWorkModeSampling;
  uint32_t seq_num = 1;
};

// cmd 0x0100, REQ from the host, with key_num 2: {0x0006, 8, ip[4], host port
// u16, sensor port u16} and {0x001A, 1, work_mode} (docs/livox-mid360.md §6.4:
// the body is key_num u16, rsvd u16, then {key u16, length u16, value}).
std::vector<uint8_t> EncodeDestinationCommand(const DestinationCommand& command);

// The acknowledgement of a 0x0100 request: ret_code u8 then error_key u16
// (docs/livox-mid360.md §6.4). OK for ret_code 0; FailedPrecondition naming the
// return code (docs/livox-mid360.md §6.4 "Return codes") and the key otherwise;
// InvalidArgument for a frame that is not an ACK of cmd 0x0100 with seq_num.
absl::Status CheckSetParametersAck(absl::Span<const uint8_t> datagram, uint32_t seq_num);

// "192.168.1.5" -> {192, 168, 1, 5}; InvalidArgument otherwise.
absl::StatusOr<std::array<uint8_t, 4>> ParseIpv4(const std::string& text);

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_CONTROL_H_

// MAVLink 2 frames, written from mavlink.io's "Packet Serialization"
// (section "MAVLink 2 Packet Format"):
//
//   byte 0      STX 0xFD
//   byte 1      len, the payload's length after truncation
//   byte 2, 3   incompat_flags, compat_flags (0: unsigned, nothing else)
//   byte 4      seq, counted per sending component
//   byte 5, 6   sysid, compid of the sender
//   byte 7-9    msgid, 24 bits little-endian
//   10..        payload, len bytes
//   then        checksum, little-endian: CRC-16/MCRF4XX (crc.h) of bytes 1
//               to 9 + len followed by the message's CRC_EXTRA byte
//
// Payload truncation (same page, "Empty-Byte Payload Truncation"): trailing
// zero bytes of the payload are not sent, but the first byte always is; a
// receiver fills them back with zeros up to the message's length.
#ifndef UAVTRACK_MAVLINK_FRAME_H_
#define UAVTRACK_MAVLINK_FRAME_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::mavlink {

inline constexpr uint8_t kStx = 0xFD;
inline constexpr size_t kHeaderSize = 10;
inline constexpr size_t kChecksumSize = 2;
inline constexpr size_t kMaxPayloadSize = 255;
inline constexpr uint32_t kMaxMessageId = 0xFFFFFF;

struct FrameHeader {
  uint8_t sequence = 0;
  uint8_t system_id = 0;
  uint8_t component_id = 0;
  uint32_t message_id = 0;  // at most kMaxMessageId
};

// One unsigned frame of `payload` (a message's whole payload, at most
// kMaxPayloadSize bytes, in wire order), truncated as above.
std::vector<uint8_t> EncodeFrame(const FrameHeader& header, absl::Span<const uint8_t> payload, uint8_t crc_extra);

struct Frame {
  FrameHeader header;
  uint8_t incompat_flags = 0;
  uint8_t compat_flags = 0;
  std::vector<uint8_t> payload;  // as sent, truncated
};

// The frame `bytes` holds, exactly (a UDP datagram carries one), with its
// checksum checked against the CRC_EXTRA `crc_extra_of` gives for its
// message id: InvalidArgument for bytes that are no unsigned MAVLink 2
// frame of that length, NotFound for a message id `crc_extra_of` does not
// know, DataLoss for a wrong checksum.
absl::StatusOr<Frame> DecodeFrame(absl::Span<const uint8_t> bytes,
                                  absl::FunctionRef<std::optional<uint8_t>(uint32_t)> crc_extra_of);

}  // namespace uavtrack::mavlink

#endif  // UAVTRACK_MAVLINK_FRAME_H_

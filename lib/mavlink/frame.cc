#include "lib/mavlink/frame.h"

#include <algorithm>

#include "absl/strings/str_format.h"
#include "lib/mavlink/crc.h"

namespace uavtrack::mavlink {
namespace {

uint16_t Checksum(absl::Span<const uint8_t> header_and_payload, uint8_t crc_extra) {
  // The checksum leaves out the STX.
  const uint16_t crc = Crc16Mcrf4xx(header_and_payload.subspan(1));
  return Crc16Mcrf4xx(absl::MakeConstSpan(&crc_extra, 1), crc);
}

}  // namespace

std::vector<uint8_t> EncodeFrame(const FrameHeader& header, absl::Span<const uint8_t> payload, uint8_t crc_extra) {
  size_t length = payload.size();
  while (length > 1 && payload[length - 1] == 0) --length;
  std::vector<uint8_t> frame(kHeaderSize + length + kChecksumSize);
  frame[0] = kStx;
  frame[1] = static_cast<uint8_t>(length);
  frame[2] = 0;  // incompat_flags
  frame[3] = 0;  // compat_flags
  frame[4] = header.sequence;
  frame[5] = header.system_id;
  frame[6] = header.component_id;
  for (int i = 0; i < 3; ++i) frame[7 + i] = static_cast<uint8_t>((header.message_id >> (8 * i)) & 0xFF);
  std::copy(payload.begin(), payload.begin() + length, frame.begin() + kHeaderSize);
  const uint16_t checksum = Checksum(absl::MakeConstSpan(frame).first(kHeaderSize + length), crc_extra);
  frame[kHeaderSize + length] = static_cast<uint8_t>(checksum & 0xFF);
  frame[kHeaderSize + length + 1] = static_cast<uint8_t>(checksum >> 8);
  return frame;
}

absl::StatusOr<Frame> DecodeFrame(absl::Span<const uint8_t> bytes,
                                  absl::FunctionRef<std::optional<uint8_t>(uint32_t)> crc_extra_of) {
  if (bytes.size() < kHeaderSize + kChecksumSize) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%d bytes: shorter than a MAVLink 2 frame (%d)", bytes.size(), kHeaderSize + kChecksumSize));
  }
  if (bytes[0] != kStx) return absl::InvalidArgumentError(absl::StrFormat("starts with 0x%02X, not 0xFD", bytes[0]));
  Frame frame;
  frame.incompat_flags = bytes[2];
  frame.compat_flags = bytes[3];
  if (frame.incompat_flags != 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("incompat_flags 0x%02X: only unsigned frames are read", frame.incompat_flags));
  }
  const size_t length = bytes[1];
  if (bytes.size() != kHeaderSize + length + kChecksumSize) {
    return absl::InvalidArgumentError(absl::StrFormat("%d bytes for a frame whose len %d makes %d", bytes.size(),
                                                      length, kHeaderSize + length + kChecksumSize));
  }
  frame.header.sequence = bytes[4];
  frame.header.system_id = bytes[5];
  frame.header.component_id = bytes[6];
  frame.header.message_id = bytes[7] | (bytes[8] << 8) | (static_cast<uint32_t>(bytes[9]) << 16);
  const std::optional<uint8_t> crc_extra = crc_extra_of(frame.header.message_id);
  if (!crc_extra.has_value()) {
    return absl::NotFoundError(absl::StrFormat("message id %d: no CRC_EXTRA known", frame.header.message_id));
  }
  const uint16_t expected = Checksum(bytes.first(kHeaderSize + length), *crc_extra);
  const uint16_t sent = bytes[kHeaderSize + length] | (bytes[kHeaderSize + length + 1] << 8);
  if (sent != expected) {
    return absl::DataLossError(
        absl::StrFormat("message id %d: checksum 0x%04X, expected 0x%04X", frame.header.message_id, sent, expected));
  }
  frame.payload.assign(bytes.begin() + kHeaderSize, bytes.begin() + kHeaderSize + length);
  return frame;
}

}  // namespace uavtrack::mavlink

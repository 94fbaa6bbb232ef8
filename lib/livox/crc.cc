#include "lib/livox/crc.h"

namespace uavtrack::livox {

// Bitwise rather than table-driven: control frames are tens of bytes and a
// data packet's 1.4 kB at 2,083 packets/s is a few MB/s, far below what even
// the bitwise loop does.
uint16_t Crc16CcittFalse(absl::Span<const uint8_t> bytes) {
  uint16_t crc = 0xFFFF;
  for (const uint8_t b : bytes) {
    crc ^= static_cast<uint16_t>(b) << 8;
    for (int k = 0; k < 8; ++k) crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021) : crc << 1;
  }
  return crc;
}

uint32_t Crc32(absl::Span<const uint8_t> bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (const uint8_t b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc & 1) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace uavtrack::livox

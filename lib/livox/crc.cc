#include "lib/livox/crc.h"

namespace uavtrack::livox {

// Bitwise rather than table-driven: control frame headers are tens of bytes.
uint16_t Crc16CcittFalse(absl::Span<const uint8_t> bytes) {
  uint16_t crc = 0xFFFF;
  for (const uint8_t b : bytes) {
    crc ^= static_cast<uint16_t>(b) << 8;
    for (int k = 0; k < 8; ++k) crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021) : crc << 1;
  }
  return crc;
}

}  // namespace uavtrack::livox

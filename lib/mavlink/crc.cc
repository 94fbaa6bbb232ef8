#include "lib/mavlink/crc.h"

namespace uavtrack::mavlink {
namespace {

constexpr uint16_t kReflectedPolynomial = 0x8408;  // 0x1021, bit-reversed

// Reflected input: the least significant bit of each byte goes in first.
uint16_t Feed(uint16_t crc, uint8_t byte) {
  crc ^= byte;
  for (int bit = 0; bit < 8; ++bit) crc = (crc & 1u) ? (crc >> 1) ^ kReflectedPolynomial : crc >> 1;
  return crc;
}

}  // namespace

uint16_t Crc16Mcrf4xx(absl::Span<const uint8_t> bytes, uint16_t crc) {
  for (uint8_t b : bytes) crc = Feed(crc, b);
  return crc;
}

uint16_t Crc16Mcrf4xx(absl::string_view text, uint16_t crc) {
  for (char c : text) crc = Feed(crc, static_cast<uint8_t>(c));
  return crc;
}

}  // namespace uavtrack::mavlink

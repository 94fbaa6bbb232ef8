// The checksum of MAVLink frames: CRC-16/MCRF4XX in the catalogue of
// parametrised CRC algorithms (G. Cook, "Catalogue of parametrised CRC
// algorithms", reveng.sourceforge.io): width 16, poly 0x1021 reflected as
// 0x8408, init 0xFFFF, refin and refout, xorout 0, check 0x6F91 for
// "123456789". MAVLink calls it X.25 (mavlink.io, "Packet Serialization",
// section "Checksum"). lib/livox/crc.h holds the Livox protocol's unreflected
// CCITT-FALSE, a different CRC of the same polynomial.
#ifndef UAVTRACK_MAVLINK_CRC_H_
#define UAVTRACK_MAVLINK_CRC_H_

#include <cstdint>

#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace uavtrack::mavlink {

inline constexpr uint16_t kCrcInit = 0xFFFF;

// Feeds `bytes` into a running CRC (start from kCrcInit); the CRC of a
// whole is that of its pieces fed in order.
uint16_t Crc16Mcrf4xx(absl::Span<const uint8_t> bytes, uint16_t crc = kCrcInit);
uint16_t Crc16Mcrf4xx(absl::string_view text, uint16_t crc = kCrcInit);

}  // namespace uavtrack::mavlink

#endif  // UAVTRACK_MAVLINK_CRC_H_

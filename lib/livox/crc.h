// The two CRCs of the Livox protocol (docs/livox-mid360.md §7, from the Livox
// wiki's "CRC Algorithm" table): CRC-16/CCITT-FALSE over a control frame's
// header, here, and the zlib/Ethernet CRC-32 over a control frame's data and
// over a data packet's timestamp + points, which is uavtrack::Crc32
// (lib/core/crc32.h, shared with MCAP). Verified here only against the standard
// catalogue check values for "123456789" (0x29B1, 0xCBF43926), which come from
// the general CRC catalogue, not from Livox; SDK2's own implementation was not
// read (docs/livox-mid360.md §9.12) [unverified against a capture].
#ifndef UAVTRACK_LIVOX_CRC_H_
#define UAVTRACK_LIVOX_CRC_H_

#include <cstdint>

#include "absl/types/span.h"

namespace uavtrack::livox {

// Poly 0x1021, init 0xFFFF, no reflection, xorout 0.
uint16_t Crc16CcittFalse(absl::Span<const uint8_t> bytes);

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_CRC_H_

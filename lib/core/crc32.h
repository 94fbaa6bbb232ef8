// The CRC-32 of zlib, PNG and Ethernet (the catalogue's CRC-32/ISO-HDLC:
// poly 0x04C11DB7 reflected as 0xEDB88320, init and xorout 0xFFFFFFFF,
// check value 0xCBF43926 for "123456789"). One implementation for the
// formats that use it: the Livox protocol (lib/livox/crc.h) and MCAP, which
// checks one on every chunk it decompresses (a 320 kB LiDAR scan), so it is
// fast: carry-less multiplication folding (PCLMULQDQ) on x86-64 CPUs that
// have it, else slicing-by-8 tables (eight bytes per step).
#ifndef UAVTRACK_CORE_CRC32_H_
#define UAVTRACK_CORE_CRC32_H_

#include <cstdint>

#include "absl/types/span.h"

namespace uavtrack {

uint32_t Crc32(absl::Span<const uint8_t> bytes);

// For data that arrives in pieces: start with crc = 0 and feed each piece;
// Crc32Update(Crc32Update(0, a), b) == Crc32(a followed by b).
uint32_t Crc32Update(uint32_t crc, absl::Span<const uint8_t> bytes);

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_CRC32_H_

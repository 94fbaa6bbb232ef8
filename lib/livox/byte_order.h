// Little-endian reads and writes of the Livox wire formats
// (docs/livox-mid360.md §1: every field is little-endian and byte-packed),
// independent of the host's order.
#ifndef UAVTRACK_LIVOX_BYTE_ORDER_H_
#define UAVTRACK_LIVOX_BYTE_ORDER_H_

#include <cstdint>
#include <cstring>
#include <vector>

namespace uavtrack::livox {

inline uint64_t LoadLe(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= uint64_t{p[i]} << (8 * i);
  return v;
}
inline uint16_t LoadU16(const uint8_t* p) { return static_cast<uint16_t>(LoadLe(p, 2)); }
inline uint32_t LoadU32(const uint8_t* p) { return static_cast<uint32_t>(LoadLe(p, 4)); }
inline uint64_t LoadU64(const uint8_t* p) { return LoadLe(p, 8); }
inline float LoadF32(const uint8_t* p) {
  const uint32_t bits = LoadU32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

inline void StoreLe(uint8_t* p, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline void AppendLe(std::vector<uint8_t>& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void AppendF32(std::vector<uint8_t>& out, float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  AppendLe(out, bits, 4);
}

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_BYTE_ORDER_H_

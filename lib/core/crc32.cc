#include "lib/core/crc32.h"

#include <array>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace uavtrack {
namespace {

constexpr uint32_t kReflectedPolynomial = 0xEDB88320u;

using Crc32Tables = std::array<std::array<uint32_t, 256>, 8>;

// Slicing-by-8 (Kounavis and Berry, "A Systematic Approach to Building High
// Performance Software-Based CRC Generators", 2005): tables[0] is the
// classic byte table; tables[k][b] is the CRC of byte b followed by k zero
// bytes, so that eight input bytes are folded in with eight lookups.
constexpr Crc32Tables MakeCrc32Tables() {
  Crc32Tables tables{};
  for (uint32_t b = 0; b < 256; ++b) {
    uint32_t crc = b;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1) ? (crc >> 1) ^ kReflectedPolynomial : crc >> 1;
    tables[0][b] = crc;
  }
  for (uint32_t b = 0; b < 256; ++b) {
    for (size_t k = 1; k < 8; ++k) {
      const uint32_t previous = tables[k - 1][b];
      tables[k][b] = (previous >> 8) ^ tables[0][previous & 0xFF];
    }
  }
  return tables;
}

constexpr Crc32Tables kCrc32Tables = MakeCrc32Tables();

uint32_t LoadLittleEndian32(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}

// The register (not inverted) after `n` more bytes.
uint32_t SlicingBy8(uint32_t state, const uint8_t* p, size_t n) {
  const Crc32Tables& t = kCrc32Tables;
  for (; n >= 8; n -= 8, p += 8) {
    const uint32_t low = LoadLittleEndian32(p) ^ state;
    const uint32_t high = LoadLittleEndian32(p + 4);
    state = t[7][low & 0xFF] ^ t[6][(low >> 8) & 0xFF] ^ t[5][(low >> 16) & 0xFF] ^ t[4][low >> 24] ^
            t[3][high & 0xFF] ^ t[2][(high >> 8) & 0xFF] ^ t[1][(high >> 16) & 0xFF] ^ t[0][high >> 24];
  }
  for (; n > 0; --n, ++p) state = (state >> 8) ^ t[0][(state ^ *p) & 0xFF];
  return state;
}

#if defined(__x86_64__)
#define UAVTRACK_CRC32_CLMUL __attribute__((target("pclmul,sse4.1")))

// x folded over 128 bits onto `next`: x.lo * k.lo ^ x.hi * k.hi ^ next.
UAVTRACK_CRC32_CLMUL __m128i FoldOnto(__m128i x, __m128i k, __m128i next) {
  return _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(x, k, 0x00), _mm_clmulepi64_si128(x, k, 0x11)), next);
}

UAVTRACK_CRC32_CLMUL __m128i Load128(const uint8_t* p) {
  return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
}

// Folding with carry-less multiplication (Gopal et al., Intel, "Fast CRC
// Computation for Generic Polynomials Using PCLMULQDQ Instruction", 2009):
// four 128-bit lanes folded 64 bytes at a time, then onto one lane, then
// reduced to 32 bits by Barrett reduction. The constants are x^k mod P for
// the reflected polynomial (the paper's k1..k5, P' and mu), as the Linux
// kernel's crc32-pclmul uses them. n >= 64 and a multiple of 16.
UAVTRACK_CRC32_CLMUL uint32_t FoldWithClmul(uint32_t state, const uint8_t* p, size_t n) {
  const __m128i k1k2 = _mm_set_epi64x(0x1c6e41596, 0x154442bd4);
  const __m128i k3k4 = _mm_set_epi64x(0x0ccaa009e, 0x1751997d0);
  const __m128i k5 = _mm_set_epi64x(0, 0x163cd6124);
  const __m128i poly_mu = _mm_set_epi64x(0x1f7011641, 0x1db710641);
  const __m128i low32 = _mm_set_epi32(0, 0, 0, -1);
  __m128i x1 = _mm_xor_si128(Load128(p), _mm_cvtsi32_si128(static_cast<int>(state)));
  __m128i x2 = Load128(p + 16), x3 = Load128(p + 32), x4 = Load128(p + 48);
  for (p += 64, n -= 64; n >= 64; p += 64, n -= 64) {
    x1 = FoldOnto(x1, k1k2, Load128(p));
    x2 = FoldOnto(x2, k1k2, Load128(p + 16));
    x3 = FoldOnto(x3, k1k2, Load128(p + 32));
    x4 = FoldOnto(x4, k1k2, Load128(p + 48));
  }
  x1 = FoldOnto(FoldOnto(FoldOnto(x1, k3k4, x2), k3k4, x3), k3k4, x4);
  for (; n >= 16; p += 16, n -= 16) x1 = FoldOnto(x1, k3k4, Load128(p));
  // 128 bits to 64, then to 32 bits followed by 32 zero bits.
  x1 = _mm_xor_si128(_mm_srli_si128(x1, 8), _mm_clmulepi64_si128(x1, k3k4, 0x10));
  x1 = _mm_xor_si128(_mm_srli_si128(x1, 4), _mm_clmulepi64_si128(_mm_and_si128(x1, low32), k5, 0x00));
  // Barrett reduction: the quotient by mu, times P, cancels all but the remainder.
  __m128i t = _mm_and_si128(_mm_clmulepi64_si128(_mm_and_si128(x1, low32), poly_mu, 0x10), low32);
  x1 = _mm_xor_si128(x1, _mm_clmulepi64_si128(t, poly_mu, 0x00));
  return static_cast<uint32_t>(_mm_extract_epi32(x1, 1));
}

bool CpuHasClmul() {
  static const bool has = __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("sse4.1");
  return has;
}
#endif

}  // namespace

uint32_t Crc32Update(uint32_t crc, absl::Span<const uint8_t> bytes) {
  uint32_t state = ~crc;
  const uint8_t* p = bytes.data();
  size_t n = bytes.size();
#if defined(__x86_64__)
  if (n >= 64 && CpuHasClmul()) {
    const size_t folded = n & ~size_t{15};
    state = FoldWithClmul(state, p, folded);
    p += folded;
    n -= folded;
  }
#endif
  return ~SlicingBy8(state, p, n);
}

uint32_t Crc32(absl::Span<const uint8_t> bytes) { return Crc32Update(0, bytes); }

}  // namespace uavtrack

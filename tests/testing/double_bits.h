// Doubles that are hard to write as text and read back, and a bit-for-bit
// comparison: for the tests that files keep every number exactly.
#ifndef UAVTRACK_TESTS_TESTING_DOUBLE_BITS_H_
#define UAVTRACK_TESTS_TESTING_DOUBLE_BITS_H_

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace uavtrack::testing_util {

// The bits of a double, so that -0.0 and 0.0 differ and == means the same
// value to the last bit.
inline uint64_t Bits(double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof(bits));
  return bits;
}

// Finite doubles of every kind: zeros of both signs, the smallest subnormal
// and the largest subnormal, the smallest normal, the largest finite, sums
// with long binary expansions (0.1 + 0.2), huge and tiny magnitudes, then
// `random` uniformly random finite bit patterns (every exponent equally
// likely) and as many values of the magnitudes a LiDAR scene has.
inline std::vector<double> AwkwardDoubles(int random, uint32_t seed) {
  using limits = std::numeric_limits<double>;
  std::vector<double> values = {0.0, -0.0, 0.1 + 0.2, 0.1, 1.0 / 3.0, -2.0 / 3.0, 1e300, -1e300, 1e-300,
                                limits::denorm_min(), -limits::denorm_min(), std::nextafter(limits::min(), 0.0),
                                limits::min(), limits::max(), -limits::max(), limits::epsilon(),
                                1.0 + limits::epsilon(), 101.123456789, 1700000000.1, 9007199254740993.0};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> metres(-500.0, 500.0);
  for (int i = 0; i < random; ++i) {
    double v;
    do {
      const uint64_t bits = rng();
      std::memcpy(&v, &bits, sizeof(v));
    } while (!std::isfinite(v));
    values.push_back(v);
    values.push_back(metres(rng));
  }
  return values;
}

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_DOUBLE_BITS_H_

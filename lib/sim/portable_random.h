// Random draws that give the same numbers with every standard library: the
// std::uniform_*_distribution and std::normal_distribution algorithms are
// left to the library (libstdc++ and libc++ differ), while std::mt19937_64's
// output is fixed by the standard. Everything the simulator draws from a
// seed and promises to reproduce across builds (scenario families, ray
// dropout, pose noise) goes through these mappings.
#ifndef UAVTRACK_SIM_PORTABLE_RANDOM_H_
#define UAVTRACK_SIM_PORTABLE_RANDOM_H_

#include <cmath>
#include <cstdint>
#include <random>

namespace uavtrack::sim {

// A seed for an independent stream `stream` of `seed` (SplitMix64's
// finaliser of their mix): streams drawn for different purposes from one
// seed share no state, so enabling one feature never shifts another's
// numbers.
inline uint64_t DeriveSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The streams the simulator draws from one seed, each for one purpose; a
// number is never used for two. The range noise (lidar_model.h) draws from
// the seed itself.
inline constexpr uint64_t kDropoutStream = 1;         // LidarModel's ray dropout
inline constexpr uint64_t kPoseBiasStream = 2;        // PoseNoise's bias periods and phases
inline constexpr uint64_t kPoseWhiteNoiseStream = 3;  // PoseNoise's white noise
inline constexpr uint64_t kFamilyDrawStream = 16;     // + the family's index: its scene

// Uniform in [0, 1): the top 53 bits of one draw.
inline double UnitUniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Uniform in [lo, hi).
inline double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * UnitUniform(rng);
}

// Uniform over the integers lo..hi, both included (lo <= hi); the modulo
// bias is below 2^-40 for any range the simulator draws.
inline int UniformInt(std::mt19937_64& rng, int lo, int hi) {
  const uint64_t span = static_cast<uint64_t>(static_cast<int64_t>(hi) - lo) + 1;
  return lo + static_cast<int>(rng() % span);
}

// True with probability p.
inline bool Bernoulli(std::mt19937_64& rng, double p) { return UnitUniform(rng) < p; }

// A standard normal variate by the Box-Muller transform (two draws, one
// variate: no state carried between calls).
inline double StandardNormal(std::mt19937_64& rng) {
  const double u = 1.0 - UnitUniform(rng);  // (0, 1]: log(u) is finite
  const double v = UnitUniform(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
}

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_PORTABLE_RANDOM_H_

// Counter-based random numbers: every value is a pure function of (seed, counters), so a wind gust
// or a sensor's noise is the same in Simbody and in the reference, on any thread, at any time.
// splitmix64 (Steele, Lea and Flood 2014) mixes the counters; Box-Muller turns two uniforms into a
// Gaussian.
#pragma once

#include <cmath>
#include <cstdint>

namespace hummingbird {

inline uint64_t splitmix64_mix(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A hash of (seed, a, b, c).
inline uint64_t seeded_hash(uint64_t seed, uint64_t a, uint64_t b, uint64_t c) {
  return splitmix64_mix(splitmix64_mix(splitmix64_mix(splitmix64_mix(seed) ^ a) ^ b) ^ c);
}

// Uniform in (0, 1), never 0 or 1 (53 random bits, offset by half a unit).
inline double seeded_uniform(uint64_t seed, uint64_t a, uint64_t b, uint64_t c) {
  return (static_cast<double>(seeded_hash(seed, a, b, c) >> 11) + 0.5) * 0x1.0p-53;
}

// Standard normal (mean 0, variance 1), by Box-Muller from two seeded uniforms.
inline double seeded_gaussian(uint64_t seed, uint64_t a, uint64_t b) {
  const double u1 = seeded_uniform(seed, a, b, 0), u2 = seeded_uniform(seed, a, b, 1);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

}  // namespace hummingbird

// Counter-based random numbers (as in HOOMD-blue): a pure function of (seed, stream, particle id,
// counter), so the numbers do not depend on threads, neighbour order or restarts. The mixing
// is the SplitMix64 finaliser applied to a chained key (Steele, Lea & Flood 2014).
#pragma once

#include <cmath>
#include <cstdint>

#include "engine/vec3.hpp"

namespace densa::engine {

enum class RngStream : std::uint64_t {
  active_set = 1,
  phase = 2,
  direction = 3,
  packing = 4,
  run_length = 5
};

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline std::uint64_t counter_hash(std::uint64_t seed, RngStream stream, std::uint64_t id,
                                  std::uint64_t counter) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ static_cast<std::uint64_t>(stream));
  h = splitmix64(h ^ id);
  return splitmix64(h ^ counter);
}

// Uniform in [0, 1) with 53 random bits.
inline double counter_uniform(std::uint64_t seed, RngStream stream, std::uint64_t id,
                              std::uint64_t counter) {
  return static_cast<double>(counter_hash(seed, stream, id, counter) >> 11) * 0x1.0p-53;
}

// Unit vector uniform on the sphere: z = 2u1 - 1, phi = 2 pi u2 (Archimedes).
inline Vec3 counter_unit_vector(std::uint64_t seed, RngStream stream, std::uint64_t id,
                                std::uint64_t counter) {
  const double z = 2.0 * counter_uniform(seed, stream, id, 2 * counter) - 1.0;
  const double phi = 2.0 * M_PI * counter_uniform(seed, stream, id, 2 * counter + 1);
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

}  // namespace densa::engine

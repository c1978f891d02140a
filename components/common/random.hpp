// Reproducible pseudo-random numbers for road and noise sources.
#pragma once

#include <cstdint>

namespace hpsim {

// A uniform number in [0, 1) from (seed, index) alone (SplitMix64): a sequence is the
// same whatever else runs and however often it is evaluated.
inline double uniform_from(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + (index + 1) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace hpsim

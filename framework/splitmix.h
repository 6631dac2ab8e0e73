// SplitMix64's finalizer (Steele, Lea and Flood, 2014): a bijection of
// 64-bit words that mixes every input bit into every output bit. Hashed
// counters (seed, sample, entry) give independent-looking uniform numbers
// with no generator state to share: the noise blocks' samples and a
// study's draws are made so, and each is the same on every machine.
#pragma once

#include <cstdint>

namespace blockwork {

/// SplitMix64's output function of `z`.
constexpr std::uint64_t SplitMix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace blockwork

#pragma once
// Deterministic hashing for seeded randomness (SplitMix64 finaliser): the same inputs give the
// same numbers on every platform and thread count, unlike <random>'s distributions.
#include <cstdint>

namespace inkmat {

constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// A uniform double in [0, 1) from a 64-bit hash.
constexpr double unit_double(std::uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }

}  // namespace inkmat

#pragma once
// Seedless, hash-based noise for solid textures and procedural scene content. Pure functions
// of their arguments: the same point gives the same value on every thread and every run.
#include <cstdint>

#include "evg/core/pose.hpp"

namespace evg::sim {

/// 64-bit integer mix (splitmix64 finaliser): a well-spread hash of `x`.
[[nodiscard]] std::uint64_t hash64(std::uint64_t x);

/// Hash of an integer lattice point, mapped to [0, 1): a 32-bit avalanche mix (MurmurHash3's
/// finaliser) of a linear combination of the coordinates (wrapping modulo 2^32).
[[nodiscard]] double lattice_hash(std::int64_t x, std::int64_t y, std::int64_t z);

/// Value noise in [0, 1] at `p` (lattice spacing 1): hashed corner values, quintic blend.
[[nodiscard]] double value_noise(const Vec3& p);

/// Sum of `octaves` value-noise layers, each twice as fine and half as strong; in [0, 1].
[[nodiscard]] double fractal_noise(const Vec3& p, int octaves);

/// Deterministic uniform numbers from a seed (for procedural placement, not textures).
class HashRandom {
 public:
  explicit HashRandom(std::uint64_t seed) : state_(seed) {}
  /// Next value in [0, 1).
  double uniform();
  /// Next value in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

}  // namespace evg::sim

#pragma once
// Seedless, hash-based noise for solid textures and procedural scene content. Pure functions
// of their arguments: the same point gives the same value on every thread and every run.
#include <array>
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

/// value_noise() at four points at once, equal to it bit for bit (AVX2 lanes where the CPU
/// has them; value_noise() is the reference the tests compare it with).
[[nodiscard]] std::array<double, 4> value_noise4(const std::array<Vec3, 4>& p);

/// Sum of `octaves` value-noise layers, each twice as fine and half as strong; in [0, 1].
[[nodiscard]] double fractal_noise(const Vec3& p, int octaves);

/// The point fractal_noise() samples for `octave` (2^octave times finer, offset so that the
/// lattices of different octaves do not line up). Inline: the textures call it per sample.
[[nodiscard]] inline Vec3 octave_point(const Vec3& p, int octave) {
  return p * double(std::int64_t(1) << octave) + Vec3::Constant(17.31 * octave);
}

/// fractal_noise() of `octaves` (at most 4) from the octaves' values, value_noise() at
/// octave_point(p, o) in `values[o]`: the same sum in the same order.
[[nodiscard]] inline double fractal_of(const std::array<double, 4>& values, int octaves) {
  double sum = 0.0, weight = 1.0, total = 0.0;
  for (int o = 0; o < octaves && o < 4; ++o) {
    sum += weight * values[std::size_t(o)];
    total += weight;
    weight *= 0.5;
  }
  return total > 0.0 ? sum / total : 0.5;
}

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

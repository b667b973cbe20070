#pragma once
// Seeded random streams for the simulator. std:: distributions differ between standard
// libraries, so the draws are written here: the same seed gives the same data set anywhere.
#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace evg::sim {

/// splitmix64 finaliser: a well-mixed 64-bit hash.
[[nodiscard]] inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

/// A seed for one purpose of a run, e.g. derive_seed(seed, {kStreamPoses, view}): independent
/// streams that do not depend on the order in which threads draw from them.
[[nodiscard]] inline std::uint64_t derive_seed(std::uint64_t seed,
                                               std::initializer_list<std::uint64_t> keys) {
  std::uint64_t h = mix64(seed);
  for (const std::uint64_t k : keys) h = mix64(h ^ mix64(k + 0x632be59bd9b4e019ull));
  return h;
}

/// Stream tags, so that adding a new use of randomness never shifts an existing one.
enum StreamTag : std::uint64_t {
  kStreamCameras = 1,
  kStreamCalibration = 2,
  kStreamJitter = 3,
  kStreamDrift = 4,
  kStreamSensorNoise = 5,
  kStreamStopError = 6,
};

/// splitmix64 generator with uniform and normal draws.
class SeededStream {
 public:
  explicit SeededStream(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ull;
    return mix64(state_);
  }
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller; one of the pair is dropped to keep the stream stateless).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace evg::sim

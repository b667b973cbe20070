#include <cmath>

#include "evg/sim/scene_noise.hpp"

namespace evg::sim {
namespace {

constexpr double kInv53 = 1.0 / 9007199254740992.0;  // 2^-53

double quintic(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

double lerp(double a, double b, double t) { return a + (b - a) * t; }

}  // namespace

std::uint64_t hash64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double lattice_hash(std::int64_t x, std::int64_t y, std::int64_t z) {
  std::uint64_t h = hash64(std::uint64_t(x));
  h = hash64(h ^ std::uint64_t(y));
  h = hash64(h ^ std::uint64_t(z));
  return double(h >> 11) * kInv53;
}

double value_noise(const Vec3& p) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto ix = std::int64_t(fx), iy = std::int64_t(fy), iz = std::int64_t(fz);
  const double tx = quintic(p.x() - fx), ty = quintic(p.y() - fy), tz = quintic(p.z() - fz);
  double plane[2];
  for (int dz = 0; dz < 2; ++dz) {
    const double a = lerp(lattice_hash(ix, iy, iz + dz), lattice_hash(ix + 1, iy, iz + dz), tx);
    const double b =
        lerp(lattice_hash(ix, iy + 1, iz + dz), lattice_hash(ix + 1, iy + 1, iz + dz), tx);
    plane[dz] = lerp(a, b, ty);
  }
  return lerp(plane[0], plane[1], tz);
}

double fractal_noise(const Vec3& p, int octaves) {
  double sum = 0.0, weight = 1.0, total = 0.0, frequency = 1.0;
  for (int o = 0; o < octaves; ++o) {
    // Offset each octave so lattice points of different octaves do not line up.
    sum += weight * value_noise(p * frequency + Vec3::Constant(17.31 * o));
    total += weight;
    weight *= 0.5;
    frequency *= 2.0;
  }
  return total > 0.0 ? sum / total : 0.5;
}

double HashRandom::uniform() {
  state_ = hash64(state_);
  return double(state_ >> 11) * kInv53;
}

}  // namespace evg::sim

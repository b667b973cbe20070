#include <cmath>

#include "evg/sim/scene_noise.hpp"

namespace evg::sim {
namespace {

constexpr double kInv53 = 1.0 / 9007199254740992.0;  // 2^-53
constexpr double kInv32 = 1.0 / 4294967296.0;        // 2^-32
// Odd multipliers of the lattice coordinates (from the golden ratio and friends).
constexpr std::uint32_t kX = 0x8da6b343u, kY = 0xd8163841u, kZ = 0xcb1ab31fu;

std::uint32_t fmix32(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

std::uint32_t lattice_key(std::int64_t x, std::int64_t y, std::int64_t z) {
  return std::uint32_t(x) * kX + std::uint32_t(y) * kY + std::uint32_t(z) * kZ;
}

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
  return double(fmix32(lattice_key(x, y, z))) * kInv32;
}

double value_noise(const Vec3& p) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const std::uint32_t key = lattice_key(std::int64_t(fx), std::int64_t(fy), std::int64_t(fz));
  const double tx = quintic(p.x() - fx), ty = quintic(p.y() - fy), tz = quintic(p.z() - fz);
  // Unsigned arithmetic wraps, so key + kX is the key of (x + 1, y, z), and so on.
  auto corner = [](std::uint32_t k) { return double(fmix32(k)) * kInv32; };
  double plane[2];
  for (int dz = 0; dz < 2; ++dz) {
    const std::uint32_t k = key + (dz ? kZ : 0u);
    const double a = lerp(corner(k), corner(k + kX), tx);
    const double b = lerp(corner(k + kY), corner(k + kX + kY), tx);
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

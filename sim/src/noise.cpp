#include <array>
#include <cmath>

#include "evg/sim/scene_noise.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#define EVG_NOISE_X86 1
#endif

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

#ifdef EVG_NOISE_X86
// value_noise() in four lanes. Every step is the scalar code's own operation in its own
// order, with no fused multiply-add (the target has none), so each lane equals the scalar
// result bit for bit; the tests compare them.
#define EVG_AVX2 __attribute__((target("avx2")))

EVG_AVX2 __m256d quintic4(__m256d t) {
  const __m256d t3 = _mm256_mul_pd(_mm256_mul_pd(t, t), t);
  const __m256d inner = _mm256_sub_pd(_mm256_mul_pd(t, _mm256_set1_pd(6.0)), _mm256_set1_pd(15.0));
  return _mm256_mul_pd(t3, _mm256_add_pd(_mm256_mul_pd(t, inner), _mm256_set1_pd(10.0)));
}

EVG_AVX2 __m256d lerp4(__m256d a, __m256d b, __m256d t) {
  return _mm256_add_pd(a, _mm256_mul_pd(_mm256_sub_pd(b, a), t));
}

// The low 32 bits of each lane's integer value (|v| < 2^51): added to 1.5 * 2^52 it is the
// mantissa's low bits, so this equals std::uint32_t(std::int64_t(v)).
EVG_AVX2 __m128i low32(__m256d integral) {
  const __m256i bits =
      _mm256_castpd_si256(_mm256_add_pd(integral, _mm256_set1_pd(6755399441055744.0)));
  const __m256i packed =
      _mm256_permutevar8x32_epi32(bits, _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6));
  return _mm256_castsi256_si128(packed);
}

// fmix32 of eight keys, then each as a double in [0, 1): u = (u ^ 2^31) + 2^31 is exact.
EVG_AVX2 void corners4(__m128i k0, __m128i k1, __m256d& c0, __m256d& c1) {
  __m256i h = _mm256_set_m128i(k1, k0);
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 16));
  h = _mm256_mullo_epi32(h, _mm256_set1_epi32(int(0x85ebca6bu)));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 13));
  h = _mm256_mullo_epi32(h, _mm256_set1_epi32(int(0xc2b2ae35u)));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 16));
  h = _mm256_xor_si256(h, _mm256_set1_epi32(int(0x80000000u)));
  const __m256d offset = _mm256_set1_pd(2147483648.0), scale = _mm256_set1_pd(kInv32);
  c0 = _mm256_mul_pd(_mm256_add_pd(_mm256_cvtepi32_pd(_mm256_castsi256_si128(h)), offset), scale);
  c1 = _mm256_mul_pd(_mm256_add_pd(_mm256_cvtepi32_pd(_mm256_extracti128_si256(h, 1)), offset),
                     scale);
}

EVG_AVX2 bool value_noise4_avx2(const std::array<Vec3, 4>& p, std::array<double, 4>& out) {
  const __m256d x = _mm256_setr_pd(p[0].x(), p[1].x(), p[2].x(), p[3].x());
  const __m256d y = _mm256_setr_pd(p[0].y(), p[1].y(), p[2].y(), p[3].y());
  const __m256d z = _mm256_setr_pd(p[0].z(), p[1].z(), p[2].z(), p[3].z());
  const __m256d fx = _mm256_floor_pd(x), fy = _mm256_floor_pd(y), fz = _mm256_floor_pd(z);
  // Beyond 2^51 (or NaN) the integer trick does not hold: the scalar code takes those.
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffll));
  const __m256d limit = _mm256_set1_pd(2251799813685248.0);
  const __m256d big =
      _mm256_max_pd(_mm256_and_pd(fx, abs_mask),
                    _mm256_max_pd(_mm256_and_pd(fy, abs_mask), _mm256_and_pd(fz, abs_mask)));
  if (_mm256_movemask_pd(_mm256_cmp_pd(big, limit, _CMP_LT_OQ)) != 0xf) return false;
  const __m128i key =
      _mm_add_epi32(_mm_add_epi32(_mm_mullo_epi32(low32(fx), _mm_set1_epi32(int(kX))),
                                  _mm_mullo_epi32(low32(fy), _mm_set1_epi32(int(kY)))),
                    _mm_mullo_epi32(low32(fz), _mm_set1_epi32(int(kZ))));
  const __m256d tx = quintic4(_mm256_sub_pd(x, fx)), ty = quintic4(_mm256_sub_pd(y, fy)),
                tz = quintic4(_mm256_sub_pd(z, fz));
  const __m128i dx = _mm_set1_epi32(int(kX)), dy = _mm_set1_epi32(int(kY));
  __m256d plane[2];
  for (int dz = 0; dz < 2; ++dz) {
    const __m128i k = dz ? _mm_add_epi32(key, _mm_set1_epi32(int(kZ))) : key;
    __m256d c00, c10, c01, c11;
    corners4(k, _mm_add_epi32(k, dx), c00, c10);
    corners4(_mm_add_epi32(k, dy), _mm_add_epi32(_mm_add_epi32(k, dx), dy), c01, c11);
    plane[dz] = lerp4(lerp4(c00, c10, tx), lerp4(c01, c11, tx), ty);
  }
  _mm256_storeu_pd(out.data(), lerp4(plane[0], plane[1], tz));
  return true;
}

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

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

std::array<double, 4> value_noise4(const std::array<Vec3, 4>& p) {
  std::array<double, 4> out;
#ifdef EVG_NOISE_X86
  if (cpu_has_avx2() && value_noise4_avx2(p, out)) return out;
#endif
  for (int i = 0; i < 4; ++i) out[std::size_t(i)] = value_noise(p[std::size_t(i)]);
  return out;
}

double fractal_noise(const Vec3& p, int octaves) {
  double sum = 0.0, weight = 1.0, total = 0.0;
  for (int o = 0; o < octaves; ++o) {
    sum += weight * value_noise(octave_point(p, o));
    total += weight;
    weight *= 0.5;
  }
  return total > 0.0 ? sum / total : 0.5;
}

double HashRandom::uniform() {
  state_ = hash64(state_);
  return double(state_ >> 11) * kInv53;
}

}  // namespace evg::sim

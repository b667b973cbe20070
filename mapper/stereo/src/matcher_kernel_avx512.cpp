// AVX-512 VNNI paths of the matcher kernel: a window's dot product with the patch is one
// _mm512_dpwssd_epi32 (32 products summed in pairs into int32 lanes) per 32 values; the fused
// row kernel keeps eight windows' accumulators in registers, reduces them into one vector and
// costs the eight windows there, without a round trip of the dot products through memory.
#include "matcher_kernel_avx512.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

#include <algorithm>

namespace evg::mapper::avx512 {
namespace {

constexpr int kWide = 32;  // int16 lanes of a 512-bit vector

int wide_lanes(int values) { return (values + kWide - 1) / kWide * kWide; }

// GCC 12's AVX-512 headers build some intrinsics from _mm256_undefined_si256() and then warn
// about it (a known false positive); nothing here reads an undefined lane.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define EVG_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx512vnni")))

EVG_AVX512 __m512i widen_add512(__m512i acc64, __m512i acc32) {
  const __m512i lo = _mm512_cvtepi32_epi64(_mm512_castsi512_si256(acc32));
  const __m512i hi = _mm512_cvtepi32_epi64(_mm512_extracti64x4_epi64(acc32, 1));
  return _mm512_add_epi64(acc64, _mm512_add_epi64(lo, hi));
}

// As window_dot_group_avx2 with 32 lanes and the multiply-add-accumulate in one instruction;
// spans are whole 32-lane vectors in the patch layout of this width.
template <int N>
EVG_AVX512 void window_dot_group(const std::int16_t* patch, const std::int16_t* first_centre,
                                 std::ptrdiff_t step, const PackedSpan* spans, int span_count,
                                 std::int64_t* out) {
  __m512i acc32[N], acc64[N];
  for (int n = 0; n < N; ++n) acc32[n] = acc64[n] = _mm512_setzero_si512();
  int pending = 0;
  for (int s = 0; s < span_count; ++s) {
    const std::int16_t* b = first_centre + spans[s].offset;
    const int lanes = wide_lanes(spans[s].values);
    for (int k = 0; k < lanes; k += kWide) {
      const __m512i p = _mm512_loadu_si512(patch + k);
      for (int n = 0; n < N; ++n)
        acc32[n] = _mm512_dpwssd_epi32(acc32[n], p, _mm512_loadu_si512(b + n * step + k));
    }
    patch += lanes;
    pending += lanes / kWide;
    if (pending >= 32) {  // 32 vectors of two products each stay inside int32
      for (int n = 0; n < N; ++n)
        acc64[n] = widen_add512(acc64[n], acc32[n]), acc32[n] = _mm512_setzero_si512();
      pending = 0;
    }
  }
  for (int n = 0; n < N; ++n) out[n] = _mm512_reduce_add_epi64(widen_add512(acc64[n], acc32[n]));
}

// The costs of eight windows (lanes of `mask`) from their dot products: the SSD exact in
// double (integers below 2^53) and rounded once to float, the mean term in float, as in
// window_cost_portable().
EVG_AVX512 __m256 costs8(const CostTerms& a, const WindowStatsTable& stats, std::size_t index,
                         __mmask8 mask, __m512d dot) {
  const __m512d eb = _mm512_maskz_loadu_pd(mask, stats.energy_plane.data() + index);
  const __m512d ssd_fixed =
      _mm512_sub_pd(_mm512_add_pd(_mm512_set1_pd(a.energy), eb), _mm512_add_pd(dot, dot));
  const __m256 ssd = _mm512_cvtpd_ps(
      _mm512_mul_pd(ssd_fixed, _mm512_set1_pd(1.0 / (kFixedPerGrey * kFixedPerGrey))));
  const __m256 clip = _mm256_set1_ps(a.clip), neg_clip = _mm256_set1_ps(-a.clip);
  __m256 correction = _mm256_setzero_ps();
  for (int c = 0; c < a.channels; ++c) {
    const __m256 mb = _mm256_maskz_loadu_ps(mask, stats.mean_plane[c].data() + index);
    const __m256 d = _mm256_sub_ps(_mm256_set1_ps(a.mean[c]), mb);
    const __m256 m = _mm256_min_ps(_mm256_max_ps(d, neg_clip), clip);
    const __m256 twice_m = _mm256_add_ps(m, m);
    correction =
        _mm256_add_ps(correction, _mm256_sub_ps(_mm256_mul_ps(twice_m, d), _mm256_mul_ps(m, m)));
  }
  const __m256 cost = _mm256_max_ps(
      _mm256_setzero_ps(), _mm256_sub_ps(ssd, _mm256_mul_ps(_mm256_set1_ps(a.area), correction)));
  return _mm256_div_ps(cost, _mm256_set1_ps(a.samples));
}

EVG_AVX512 __mmask8 first_lanes(int n) { return __mmask8((1u << std::min(8, n)) - 1); }

// Lane n: the sum of acc[n]'s sixteen int32 lanes, widened to int64 (a transpose-and-add tree).
EVG_AVX512 __m512i reduce8(const __m512i* acc) {
  __m512i w[8], t[4], s[2];
  for (int n = 0; n < 8; ++n)
    w[n] = _mm512_add_epi64(_mm512_cvtepi32_epi64(_mm512_castsi512_si256(acc[n])),
                            _mm512_cvtepi32_epi64(_mm512_extracti64x4_epi64(acc[n], 1)));
  for (int i = 0; i < 4; ++i)  // [a0+a1, b0+b1] per 128-bit block
    t[i] = _mm512_add_epi64(_mm512_unpacklo_epi64(w[2 * i], w[2 * i + 1]),
                            _mm512_unpackhi_epi64(w[2 * i], w[2 * i + 1]));
  for (int i = 0; i < 2; ++i)  // blocks: (a,b) lo half, (a,b) hi half, (c,d) lo, (c,d) hi
    s[i] = _mm512_add_epi64(_mm512_shuffle_i64x2(t[2 * i], t[2 * i + 1], 0x88),
                            _mm512_shuffle_i64x2(t[2 * i], t[2 * i + 1], 0xDD));
  return _mm512_add_epi64(_mm512_shuffle_i64x2(s[0], s[1], 0x88),
                          _mm512_shuffle_i64x2(s[0], s[1], 0xDD));
}

}  // namespace

bool available() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
         __builtin_cpu_supports("avx512vnni");
}

EVG_AVX512 void window_dot_run(const std::int16_t* patch, const std::int16_t* first_centre,
                               std::ptrdiff_t step, int count, const PackedSpan* spans,
                               int span_count, std::int64_t* out) {
  int i = 0;
  for (; i + 8 <= count; i += 8)
    window_dot_group<8>(patch, first_centre + i * step, step, spans, span_count, out + i);
  if (i + 4 <= count) {
    window_dot_group<4>(patch, first_centre + i * step, step, spans, span_count, out + i);
    i += 4;
  }
  if (i + 2 <= count) {
    window_dot_group<2>(patch, first_centre + i * step, step, spans, span_count, out + i);
    i += 2;
  }
  if (i < count)
    window_dot_group<1>(patch, first_centre + i * step, step, spans, span_count, out + i);
}

EVG_AVX512 void window_costs_run(const CostTerms& a, const WindowStatsTable& stats, int x, int y,
                                 int count, const std::int64_t* dots, float* out) {
  const std::size_t base = stats.index(x, y);
  for (int i = 0; i < count; i += 8) {
    const __mmask8 m = first_lanes(count - i);
    const __m512d dot = _mm512_cvtepi64_pd(_mm512_maskz_loadu_epi64(m, dots + i));
    _mm256_mask_storeu_ps(out + i, m, costs8(a, stats, base + i, m, dot));
  }
}

namespace {

// Lanes 0..3: the sums of acc[0..3]'s sixteen int32 lanes, widened to int64.
EVG_AVX512 __m512i reduce4(const __m512i* acc) {
  __m512i w[4], t[2];
  for (int n = 0; n < 4; ++n)
    w[n] = _mm512_add_epi64(_mm512_cvtepi32_epi64(_mm512_castsi512_si256(acc[n])),
                            _mm512_cvtepi32_epi64(_mm512_extracti64x4_epi64(acc[n], 1)));
  for (int i = 0; i < 2; ++i)
    t[i] = _mm512_add_epi64(_mm512_unpacklo_epi64(w[2 * i], w[2 * i + 1]),
                            _mm512_unpackhi_epi64(w[2 * i], w[2 * i + 1]));
  const __m512i s = _mm512_add_epi64(_mm512_shuffle_i64x2(t[0], t[1], 0x88),
                                     _mm512_shuffle_i64x2(t[0], t[1], 0xDD));
  return _mm512_add_epi64(_mm512_shuffle_i64x2(s, s, 0x08), _mm512_shuffle_i64x2(s, s, 0x0D));
}

// The dot products of N windows (N = 4 or 8) with the patch, in lanes 0..N-1.
template <int N>
EVG_AVX512 __m512i dots_block(const std::int16_t* patch, const PackedSpan* spans, int span_count,
                              const std::int16_t* const* centre) {
  __m512i acc[N];
  for (int n = 0; n < N; ++n) acc[n] = _mm512_setzero_si512();
  for (int s = 0; s < span_count; ++s) {
    const std::ptrdiff_t offset = spans[s].offset;
    const int lanes = wide_lanes(spans[s].values);
    for (int k = 0; k < lanes; k += kWide) {
      const __m512i pv = _mm512_loadu_si512(patch + k);
      for (int n = 0; n < N; ++n)
        acc[n] = _mm512_dpwssd_epi32(acc[n], pv, _mm512_loadu_si512(centre[n] + offset + k));
    }
    patch += lanes;
  }
  if constexpr (N == 8) {
    return reduce8(acc);
  } else {
    return reduce4(acc);
  }
}

}  // namespace

// Eight windows at a time, four where at most four are left; past the row's end the last
// window is repeated (its loads stay where the row's own windows read), its lanes not stored.
EVG_AVX512 void window_costs_row(const std::int16_t* patch, const CostTerms& a,
                                 const PackedImage& image, const PackedSpan* spans, int span_count,
                                 const WindowStatsTable& stats, int x, int y, int count,
                                 float* out) {
  const std::int16_t* first = image.at(x, y);
  const std::size_t base = stats.index(x, y);
  for (int i = 0; i < count;) {
    const int left = count - i;
    const std::int16_t* centre[8];
    for (int n = 0; n < 8; ++n) centre[n] = first + std::min(i + n, count - 1) * image.channels;
    const __m512i dots = left <= 4 ? dots_block<4>(patch, spans, span_count, centre)
                                   : dots_block<8>(patch, spans, span_count, centre);
    const __mmask8 m = first_lanes(left);
    _mm256_mask_storeu_ps(out + i, m, costs8(a, stats, base + i, m, _mm512_cvtepi64_pd(dots)));
    i += left <= 4 ? 4 : 8;
  }
}

}  // namespace evg::mapper::avx512
#pragma GCC diagnostic pop
#endif

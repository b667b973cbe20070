#include "evg/mapper/matcher_kernel.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define EVG_HAVE_X86 1
#endif

namespace evg::mapper {

float window_ssd_portable(const float* patch, const float* centre, const WindowSpan* spans,
                          int span_count) {
  // Four independent lanes so the compiler may vectorise without reassociating a sum.
  float acc[4] = {0, 0, 0, 0};
  for (int s = 0; s < span_count; ++s) {
    const float* b = centre + spans[s].offset;
    for (int k = 0; k < spans[s].floats; k += 4)
      for (int l = 0; l < 4; ++l) {
        const float d = patch[k + l] - b[k + l];
        acc[l] += d * d;
      }
    patch += spans[s].floats;
  }
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

#ifdef EVG_HAVE_X86
namespace {

__attribute__((target("avx2,fma"))) float window_ssd_avx2(const float* patch, const float* centre,
                                                          const WindowSpan* spans, int span_count) {
  __m256 acc = _mm256_setzero_ps();
  __m128 acc4 = _mm_setzero_ps();
  for (int s = 0; s < span_count; ++s) {
    const float* b = centre + spans[s].offset;
    const int n = spans[s].floats;
    int k = 0;
    for (; k + 8 <= n; k += 8) {
      const __m256 d = _mm256_sub_ps(_mm256_loadu_ps(patch + k), _mm256_loadu_ps(b + k));
      acc = _mm256_fmadd_ps(d, d, acc);
    }
    if (k < n) {  // one RGBX pixel left
      const __m128 d = _mm_sub_ps(_mm_loadu_ps(patch + k), _mm_loadu_ps(b + k));
      acc4 = _mm_fmadd_ps(d, d, acc4);
    }
    patch += n;
  }
  const __m128 sum4 =
      _mm_add_ps(_mm_add_ps(_mm256_castps256_ps128(acc), _mm256_extractf128_ps(acc, 1)), acc4);
  const __m128 pair = _mm_add_ps(sum4, _mm_movehl_ps(sum4, sum4));
  return _mm_cvtss_f32(_mm_add_ss(pair, _mm_shuffle_ps(pair, pair, 1)));
}

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}

}  // namespace
#endif

float window_ssd(const float* patch, const float* centre, const WindowSpan* spans, int span_count) {
#ifdef EVG_HAVE_X86
  if (cpu_has_avx2()) return window_ssd_avx2(patch, centre, spans, span_count);
#endif
  return window_ssd_portable(patch, centre, spans, span_count);
}

const char* window_ssd_isa() {
#ifdef EVG_HAVE_X86
  if (cpu_has_avx2()) return "avx2";
#endif
  return "portable";
}

}  // namespace evg::mapper

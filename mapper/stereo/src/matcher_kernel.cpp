#include "matcher_kernel.hpp"

#include <tbb/parallel_for.h>
#include <tbb/scalable_allocator.h>

#include <algorithm>
#include <cmath>

#include "matcher_kernel_avx512.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define EVG_HAVE_X86 1
#endif

namespace evg::mapper {
namespace {

constexpr int kLanes = 16;  // an AVX2 vector of int16

#ifdef EVG_HAVE_X86
bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
bool cpu_has_avx512vnni() {
  static const bool has = avx512::available();
  return has;
}
#endif

int lane_width() {
#ifdef EVG_HAVE_X86
  static const int width = cpu_has_avx512vnni() ? 2 * kLanes : kLanes;
  return width;
#else
  return kLanes;
#endif
}

int lanes_for(int values) {
  const int w = lane_width();
  return (values + w - 1) / w * w;
}

#ifdef EVG_HAVE_X86
__attribute__((target("avx2"))) __m256i widen_add(__m256i acc64, __m256i acc32) {
  const __m256i lo = _mm256_cvtepi32_epi64(_mm256_castsi256_si128(acc32));
  const __m256i hi = _mm256_cvtepi32_epi64(_mm256_extracti128_si256(acc32, 1));
  return _mm256_add_epi64(acc64, _mm256_add_epi64(lo, hi));
}

__attribute__((target("avx2"))) std::int64_t sum_lanes(__m256i acc64) {
  alignas(32) std::int64_t out[4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(out), acc64);
  return (out[0] + out[1]) + (out[2] + out[3]);
}

// N windows `step` values apart: each patch vector loaded once for all (loads are the bound).
// A madd lane holds two products of at most (255 * 16)^2 each: 32 vectors fit in int32 lanes,
// then they are widened into int64.
template <int N>
__attribute__((target("avx2"))) void window_dot_group_avx2(const std::int16_t* patch,
                                                           const std::int16_t* first_centre,
                                                           std::ptrdiff_t step,
                                                           const PackedSpan* spans, int span_count,
                                                           std::int64_t* out) {
  __m256i acc32[N], acc64[N];
  for (int n = 0; n < N; ++n) acc32[n] = acc64[n] = _mm256_setzero_si256();
  int pending = 0;
  for (int s = 0; s < span_count; ++s) {
    const std::int16_t* b = first_centre + spans[s].offset;
    const int lanes = lanes_for(spans[s].values);  // the patch layout's, 16 or 32
    for (int k = 0; k < lanes; k += kLanes) {
      const __m256i p = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(patch + k));
      for (int n = 0; n < N; ++n) {
        const __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + n * step + k));
        acc32[n] = _mm256_add_epi32(acc32[n], _mm256_madd_epi16(p, x));
      }
    }
    patch += lanes;
    pending += lanes / kLanes;
    if (pending >= 32) {
      for (int n = 0; n < N; ++n)
        acc64[n] = widen_add(acc64[n], acc32[n]), acc32[n] = _mm256_setzero_si256();
      pending = 0;
    }
  }
  for (int n = 0; n < N; ++n) out[n] = sum_lanes(widen_add(acc64[n], acc32[n]));
}

__attribute__((target("avx2"))) void window_dot_run_avx2(const std::int16_t* patch,
                                                         const std::int16_t* first_centre,
                                                         std::ptrdiff_t step, int count,
                                                         const PackedSpan* spans, int span_count,
                                                         std::int64_t* out) {
  int i = 0;
  for (; i + 4 <= count; i += 4)
    window_dot_group_avx2<4>(patch, first_centre + i * step, step, spans, span_count, out + i);
  for (; i + 2 <= count; i += 2)
    window_dot_group_avx2<2>(patch, first_centre + i * step, step, spans, span_count, out + i);
  for (; i < count; ++i)
    window_dot_group_avx2<1>(patch, first_centre + i * step, step, spans, span_count, out + i);
}

#endif

// std::lround for 0 <= v < 2^15, inline (v - t is exact).
std::int16_t round_half_up(float v) {
  const int t = int(v);
  return std::int16_t(t + (v - float(t) >= 0.5f));
}

}  // namespace

int patch_lane_width() { return lane_width(); }

PackedImage pack_image(const MatchImage& image) {
  PackedImage out;
  out.width = image.width;
  out.height = image.height;
  out.channels = image.channels;
  out.data.assign(std::size_t(out.stride()) * out.height + PackedImage::kSlack, 0);
  tbb::parallel_for(0, image.height, [&](int y) {
    std::int16_t* row = out.data.data() + std::ptrdiff_t(y) * out.stride();
    for (int x = 0; x < image.width; ++x) {
      const float* px = image.at(x, y);
      for (int c = 0; c < image.channels; ++c)
        row[x * image.channels + c] =
            round_half_up(std::clamp(px[c], 0.0f, 255.0f) * kFixedPerGrey);
    }
  });
  return out;
}

int patch_lanes(const std::vector<PackedSpan>& spans) {
  int n = 0;
  for (const PackedSpan& s : spans) n += lanes_for(s.values);
  return n;
}

void gather_patch(const std::int16_t* centre, const std::vector<PackedSpan>& spans,
                  std::vector<std::int16_t>* patch) {
  patch->assign(std::size_t(patch_lanes(spans)), 0);
  std::int16_t* out = patch->data();
  for (const PackedSpan& s : spans) {
    std::copy(centre + s.offset, centre + s.offset + s.values, out);
    out += lanes_for(s.values);
  }
}

std::int64_t window_dot_portable(const std::int16_t* patch, const std::int16_t* centre,
                                 const PackedSpan* spans, int span_count) {
  std::int64_t sum = 0;
  for (int s = 0; s < span_count; ++s) {
    const std::int16_t* b = centre + spans[s].offset;
    for (int k = 0; k < spans[s].values; ++k) sum += std::int32_t(patch[k]) * b[k];
    patch += lanes_for(spans[s].values);
  }
  return sum;
}

std::int64_t window_dot(const std::int16_t* patch, const std::int16_t* centre,
                        const PackedSpan* spans, int span_count) {
#ifdef EVG_HAVE_X86
  if (cpu_has_avx512vnni()) {
    std::int64_t out = 0;
    avx512::window_dot_run(patch, centre, 0, 1, spans, span_count, &out);
    return out;
  }
  if (cpu_has_avx2()) {
    std::int64_t out = 0;
    window_dot_group_avx2<1>(patch, centre, 0, spans, span_count, &out);
    return out;
  }
#endif
  return window_dot_portable(patch, centre, spans, span_count);
}

void window_dot_run(const std::int16_t* patch, const std::int16_t* first_centre,
                    std::ptrdiff_t step, int count, const PackedSpan* spans, int span_count,
                    std::int64_t* out) {
#ifdef EVG_HAVE_X86
  if (cpu_has_avx512vnni())
    return avx512::window_dot_run(patch, first_centre, step, count, spans, span_count, out);
  if (cpu_has_avx2())
    return window_dot_run_avx2(patch, first_centre, step, count, spans, span_count, out);
#endif
  for (int i = 0; i < count; ++i)
    out[i] = window_dot_portable(patch, first_centre + i * step, spans, span_count);
}

const char* window_dot_isa() {
#ifdef EVG_HAVE_X86
  if (cpu_has_avx512vnni()) return "avx512vnni";
  if (cpu_has_avx2()) return "avx2";
#endif
  return "portable";
}

std::vector<PackedSpan> packed_spans(const MatchWindow& window, const PackedImage& image) {
  std::vector<PackedSpan> spans;
  for (const WindowRun& r : window.runs)
    spans.push_back({r.dy * image.stride() + std::ptrdiff_t(r.dx0) * image.channels,
                     r.length * image.channels});
  return spans;
}

WindowStatsTable window_stats(const PackedImage& image, const MatchWindow& window) {
  const int w = image.width, h = image.height, r = window.radius, nc = image.channels;
  // Per row, prefix sums over x of (sum of squares, value per channel): 4 per entry.
  // (tbbmalloc keeps this 10 MB scratch for the next view instead of faulting fresh pages in.)
  std::vector<std::int64_t, tbb::scalable_allocator<std::int64_t>> prefix(
      std::size_t(h) * (w + 1) * 4, 0);
  tbb::parallel_for(0, h, [&](int y) {
    std::int64_t* p = prefix.data() + std::size_t(y) * (w + 1) * 4;
    const std::int16_t* px = image.at(0, y);
    for (int x = 0; x < w; ++x, px += nc) {
      std::int64_t* next = p + 4 * (x + 1);
      const std::int64_t* prev = p + 4 * x;
      next[0] = prev[0];
      for (int c = 0; c < 3; ++c) next[1 + c] = prev[1 + c] + (c < nc ? px[c] : 0);
      for (int c = 0; c < nc; ++c) next[0] += std::int64_t(px[c]) * px[c];
    }
  });
  WindowStatsTable table;
  table.width = w;
  table.channels = nc;
  table.energy_plane.assign(std::size_t(w) * h, 0.0);
  for (auto& plane : table.mean_plane) plane.assign(std::size_t(w) * h, 0.0f);
  const double to_mean = 1.0 / (double(window.area) * kFixedPerGrey);
  tbb::parallel_for(r, std::max(r, h - r), [&](int y) {
    for (int x = r; x < w - r; ++x) {
      std::int64_t sum[4] = {0, 0, 0, 0};
      for (const WindowRun& run : window.runs) {
        const std::int64_t* p = prefix.data() + std::size_t(y + run.dy) * (w + 1) * 4;
        const std::int64_t* hi = p + 4 * (x + run.dx0 + run.length);
        const std::int64_t* lo = p + 4 * (x + run.dx0);
        for (int k = 0; k < 4; ++k) sum[k] += hi[k] - lo[k];
      }
      const std::size_t i = table.index(x, y);
      table.energy_plane[i] = double(sum[0]);  // exact: below 2^53
      for (int c = 0; c < 3; ++c) table.mean_plane[c][i] = float(double(sum[1 + c]) * to_mean);
    }
  });
  return table;
}

float window_cost_portable(const CostTerms& a, const WindowStatsTable& stats, int x, int y,
                           std::int64_t dot) {
  const double ssd_fixed = a.energy + stats.energy(x, y) - 2.0 * double(dot);
  const float ssd = float(ssd_fixed * (1.0 / (kFixedPerGrey * kFixedPerGrey)));
  float correction = 0;
  for (int c = 0; c < a.channels; ++c) {
    const float d = a.mean[c] - stats.mean(c, x, y);
    const float m = std::min(std::max(d, -a.clip), a.clip);
    correction += 2.0f * m * d - m * m;
  }
  return std::max(0.0f, ssd - a.area * correction) / a.samples;
}

void window_costs_run(const CostTerms& a, const WindowStatsTable& stats, int x, int y, int count,
                      const std::int64_t* dots, float* out) {
#ifdef EVG_HAVE_X86
  if (cpu_has_avx512vnni()) return avx512::window_costs_run(a, stats, x, y, count, dots, out);
#endif
  for (int i = 0; i < count; ++i) out[i] = window_cost_portable(a, stats, x + i, y, dots[i]);
}

void window_costs_row(const std::int16_t* patch, const CostTerms& a, const PackedImage& image,
                      const std::vector<PackedSpan>& spans, const WindowStatsTable& stats, int x,
                      int y, int count, float* out) {
#ifdef EVG_HAVE_X86
  // Fused where every lane's sum stays inside int32 (32 vectors of two products of 4080^2).
  int vectors = 0;  // of 32 lanes (cheaper than patch_lanes(): this runs once per strip row)
  for (const PackedSpan& span : spans) vectors += (span.values + 31) / 32;
  if (cpu_has_avx512vnni() && vectors <= 32)
    return avx512::window_costs_row(patch, a, image, spans.data(), int(spans.size()), stats, x, y,
                                    count, out);
#endif
  constexpr int kChunk = 64;
  std::int64_t dots[kChunk];
  for (int i = 0; i < count; i += kChunk) {
    const int n = std::min(kChunk, count - i);
    window_dot_run(patch, image.at(x + i, y), image.channels, n, spans.data(), int(spans.size()),
                   dots);
    window_costs_run(a, stats, x + i, y, n, dots, out + i);
  }
}

}  // namespace evg::mapper

#pragma once
// The matcher kernel's AVX-512 VNNI paths (matcher_kernel_avx512.cpp), called by
// matcher_kernel.cpp only where available() says the CPU has them. Private to the mapper.
#include <cstddef>
#include <cstdint>

#include "matcher_kernel.hpp"

#if defined(__x86_64__) || defined(__i386__)
namespace evg::mapper::avx512 {

/// AVX-512 F, BW, DQ, VL and VNNI.
[[nodiscard]] bool available();

/// window_dot_run() for patches in 32-lane layout.
void window_dot_run(const std::int16_t* patch, const std::int16_t* first_centre,
                    std::ptrdiff_t step, int count, const PackedSpan* spans, int span_count,
                    std::int64_t* out);

/// window_costs_run().
void window_costs_run(const CostTerms& a, const WindowStatsTable& stats, int x, int y, int count,
                      const std::int64_t* dots, float* out);

/// window_costs_row() for patches of at most 32 vectors of 32 lanes (no lane overflows int32).
void window_costs_row(const std::int16_t* patch, const CostTerms& a, const PackedImage& image,
                      const PackedSpan* spans, int span_count, const WindowStatsTable& stats, int x,
                      int y, int count, float* out);

}  // namespace evg::mapper::avx512
#endif

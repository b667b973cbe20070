#pragma once
// The vectorised inner loop of the matcher: a window's sum of squared differences over
// contiguous RGBX runs. AVX2/FMA where the CPU has it (chosen once at run time), else SSE-width
// portable code.
#include <cstddef>

namespace evg::mapper {

/// One window row in floats: start relative to the centre pixel, and length (a multiple of 4).
struct WindowSpan {
  std::ptrdiff_t offset = 0;
  int floats = 0;
};

/// Sum over spans of (patch - image)^2, where `patch` holds the spans back to back and
/// `centre` points at the window centre's first float in the image.
[[nodiscard]] float window_ssd(const float* patch, const float* centre, const WindowSpan* spans,
                               int span_count);

/// Name of the instruction set window_ssd() uses on this machine ("avx2" or "portable").
[[nodiscard]] const char* window_ssd_isa();

/// The portable version, always available (tests compare the two).
[[nodiscard]] float window_ssd_portable(const float* patch, const float* centre,
                                        const WindowSpan* spans, int span_count);

}  // namespace evg::mapper

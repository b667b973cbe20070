#pragma once
// The vectorised inner loop of the matcher. Images are 16-bit fixed point (kFixedPerGrey steps
// per grey level, the resolution StereoRanger::prepare() rounds rectified images to), so a
// window's sum of squared differences is exact integer arithmetic:
//   sum (a - b)^2 = sum a^2 + sum b^2 - 2 sum a b,
// with sum a^2 and sum b^2 from a per-pixel table (window_stats) and sum a b the one
// product per window the kernel computes (AVX2 _mm256_madd_epi16 where the CPU has it, chosen
// once at run time; portable code elsewhere).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "evg/mapper/matcher.hpp"
#include "evg/mapper/rectify.hpp"

namespace evg::mapper {

/// Fixed-point steps per grey level: 1/16 grey level is far below any sensor's noise, and
/// 255 * 16 squared and summed in pairs stays inside int32 lanes.
inline constexpr int kFixedPerGrey = 16;

/// A match image as fixed point: `channels` values per pixel (3 colour, 1 grey), rows back to
/// back without borders; the buffer runs kSlack values past the last pixel so that a 16-lane
/// load starting inside the image never leaves it.
struct PackedImage {
  static constexpr int kSlack = 16;
  int width = 0;
  int height = 0;
  int channels = 3;
  std::vector<std::int16_t> data;
  [[nodiscard]] std::ptrdiff_t stride() const { return std::ptrdiff_t(width) * channels; }
  [[nodiscard]] const std::int16_t* at(int x, int y) const {
    return data.data() + std::ptrdiff_t(y) * stride() + std::ptrdiff_t(x) * channels;
  }
};

/// Rounds each grey level (clamped to 0..255) to the nearest 1/kFixedPerGrey.
[[nodiscard]] PackedImage pack_image(const MatchImage& image);

/// One window row: start relative to the centre pixel's first value, and count of values.
struct PackedSpan {
  std::ptrdiff_t offset = 0;
  int values = 0;
};

/// Values of the patch layout for `spans`: each span rounded up to a multiple of 16 lanes.
[[nodiscard]] int patch_lanes(const std::vector<PackedSpan>& spans);

/// The window around `centre` in patch layout (each span's values, then zeros to 16 lanes).
void gather_patch(const std::int16_t* centre, const std::vector<PackedSpan>& spans,
                  std::vector<std::int16_t>* patch);

/// Sum over the spans of patch * image, `patch` in patch layout, `centre` the window centre's
/// first value in the image. Reads up to 15 values past each span's end (times the zero lanes).
[[nodiscard]] std::int64_t window_dot(const std::int16_t* patch, const std::int16_t* centre,
                                      const PackedSpan* spans, int span_count);

/// window_dot() for `count` windows whose centres lie `step` values apart (one image row's
/// run of pixels), into out[0 .. count-1]: one call per run keeps the kernel's loop hot.
void window_dot_run(const std::int16_t* patch, const std::int16_t* first_centre,
                    std::ptrdiff_t step, int count, const PackedSpan* spans, int span_count,
                    std::int64_t* out);

/// The portable version, always available (tests compare the two).
[[nodiscard]] std::int64_t window_dot_portable(const std::int16_t* patch,
                                               const std::int16_t* centre, const PackedSpan* spans,
                                               int span_count);

/// Name of the instruction set window_dot() uses on this machine ("avx2" or "portable").
[[nodiscard]] const char* window_dot_isa();

/// The window's rows as spans of an image's values.
[[nodiscard]] std::vector<PackedSpan> packed_spans(const MatchWindow& window,
                                                   const PackedImage& image);

/// What a window's cost needs besides its dot product with the patch, per pixel: 16 bytes, so
/// that four neighbours share a cache line (the matcher's main memory traffic).
struct alignas(16) WindowStats {
  float mean[3] = {0, 0, 0};  ///< per channel [grey levels]
  std::uint32_t energy = 0;   ///< sum of squared values [fixed-point steps^2], if it fits
};

/// Per pixel (row-major, width x height), the stats of the window centred there; zeros where
/// the window would leave the image. Exact integer sums; means rounded once to float.
struct WindowStatsTable {
  int width = 0;
  std::vector<WindowStats> stats;
  /// Only for windows whose sums of squares may exceed 32 bits (over 258 values): all energies.
  std::vector<std::int64_t> wide_energy;
  [[nodiscard]] const WindowStats& at(int x, int y) const {
    return stats[std::size_t(y) * width + x];
  }
  [[nodiscard]] std::int64_t energy(int x, int y) const {
    return wide_energy.empty() ? std::int64_t(at(x, y).energy)
                               : wide_energy[std::size_t(y) * width + x];
  }
};

[[nodiscard]] WindowStatsTable window_stats(const PackedImage& image, const MatchWindow& window);

}  // namespace evg::mapper

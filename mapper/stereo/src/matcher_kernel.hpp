#pragma once
// The vectorised inner loop of the matcher. Images are 16-bit fixed point (kFixedPerGrey steps
// per grey level, the resolution StereoRanger::prepare() rounds rectified images to), so a
// window's sum of squared differences is exact integer arithmetic:
//   sum (a - b)^2 = sum a^2 + sum b^2 - 2 sum a b,
// with sum a^2 and sum b^2 from a per-pixel table (window_stats) and sum a b the one
// product per window the kernel computes (AVX-512 VNNI _mm512_dpwssd_epi32 or AVX2
// _mm256_madd_epi16 where the CPU has them, chosen once at run time; portable code elsewhere).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "evg/stereo/matcher.hpp"
#include "evg/stereo/rectify.hpp"

namespace evg::mapper {

/// Fixed-point steps per grey level: 1/16 grey level is far below any sensor's noise, and
/// 255 * 16 squared and summed in pairs stays inside int32 lanes.
inline constexpr int kFixedPerGrey = 16;

/// A match image as fixed point: `channels` values per pixel (3 colour, 1 grey), rows back to
/// back without borders; the buffer runs kSlack values past the last pixel so that a 32-lane
/// load starting inside the image never leaves it.
struct PackedImage {
  static constexpr int kSlack = 32;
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

/// Lanes per vector of the kernel window_dot() uses here: 32 (AVX-512), 16 (AVX2, portable).
[[nodiscard]] int patch_lane_width();

/// Values of the patch layout for `spans`: each span rounded up to patch_lane_width() lanes.
[[nodiscard]] int patch_lanes(const std::vector<PackedSpan>& spans);

/// The window around `centre` in patch layout (each span's values, then zeros to the lane width).
void gather_patch(const std::int16_t* centre, const std::vector<PackedSpan>& spans,
                  std::vector<std::int16_t>* patch);

/// Sum over the spans of patch * image, `patch` in patch layout, `centre` the window centre's
/// first value in the image. Reads up to 31 values past each span's end (times the zero lanes).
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

/// Name of the instruction set window_dot() uses here ("avx512vnni", "avx2" or "portable").
[[nodiscard]] const char* window_dot_isa();

/// The window's rows as spans of an image's values.
[[nodiscard]] std::vector<PackedSpan> packed_spans(const MatchWindow& window,
                                                   const PackedImage& image);

/// What a window's cost needs besides its dot product with the patch, per pixel (row-major,
/// width x height), as separate planes so that a row of windows is costed with vector loads:
/// the window's sum of squared values [fixed-point steps^2] (an integer, exact in double) and
/// its mean per channel [grey levels]. Zeros where the window would leave the image.
struct WindowStatsTable {
  int width = 0;
  int channels = 3;
  std::vector<double> energy_plane;
  std::vector<float> mean_plane[3];
  [[nodiscard]] std::size_t index(int x, int y) const { return std::size_t(y) * width + x; }
  [[nodiscard]] double energy(int x, int y) const { return energy_plane[index(x, y)]; }
  [[nodiscard]] float mean(int c, int x, int y) const { return mean_plane[c][index(x, y)]; }
};

/// The feature's side of a window cost and the cost's constants.
struct CostTerms {
  double energy = 0;          ///< the feature window's sum of squares [fixed-point steps^2]
  float mean[3] = {0, 0, 0};  ///< the feature window's means [grey levels]
  int channels = 3;
  float clip = 0;     ///< mean-difference clip [grey levels]
  float area = 0;     ///< window pixels
  float samples = 0;  ///< window pixels times channels
};

/// Window costs [grey levels^2] of `count` consecutive pixels of one row starting at (x, y),
/// from their dot products with the patch: max(0, SSD - area * mean term) / samples, the
/// mean term sum_c (2 m d - m^2) with d the channel's mean difference and m = clamp(d, clip).
void window_costs_run(const CostTerms& a, const WindowStatsTable& stats, int x, int y, int count,
                      const std::int64_t* dots, float* out);

/// window_dot_run() and window_costs_run() in one: the costs of the `count` windows centred at
/// (x, y), (x + 1, y), ... of `image` against `patch` (the matcher's inner loop; AVX-512 keeps
/// the dot products in registers).
void window_costs_row(const std::int16_t* patch, const CostTerms& a, const PackedImage& image,
                      const std::vector<PackedSpan>& spans, const WindowStatsTable& stats, int x,
                      int y, int count, float* out);

/// One window's cost, the plain formula (window_costs_run's portable path and its test).
[[nodiscard]] float window_cost_portable(const CostTerms& a, const WindowStatsTable& stats, int x,
                                         int y, std::int64_t dot);

[[nodiscard]] WindowStatsTable window_stats(const PackedImage& image, const MatchWindow& window);

}  // namespace evg::mapper

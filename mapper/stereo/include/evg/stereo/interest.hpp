#pragma once
// The interest operator: local maxima of colour variance, each viewing direction owned by the
// camera whose ray the other cameras see best.
#include <cstdint>
#include <vector>

#include "evg/core/image.hpp"
#include "evg/core/rig.hpp"
#include "evg/stereo/rectify.hpp"
#include "evg/stereo/stereo_params.hpp"

namespace evg::mapper {

inline constexpr std::uint8_t kNoOwner = 255;

/// For each used camera, the rig index of the camera that owns each pixel's viewing direction
/// (kNoOwner where no camera sees it well). A camera's features come from the pixels it owns.
struct SectorMaps {
  std::vector<int> cameras;                ///< rig indices, one per map
  std::vector<Image<std::uint8_t>> owner;  ///< per used camera, one channel
};

/// Nearest range [m] beyond which the ray from camera `from` along `dir_rig` (rig frame) stays
/// inside camera `to`'s image (at least `margin_px` from the edge) out to `max_range_m`;
/// +infinity if it does not.
[[nodiscard]] double nearest_visible_range(const Rig& ideal_rig, int from, int to,
                                           const Vec3& dir_rig, double margin_px,
                                           double max_range_m);

/// Each direction goes to the camera minimising the larger of the other cameras' nearest
/// visible ranges: for parallel equilateral cameras, three 120-degree sectors.
[[nodiscard]] SectorMaps assign_sectors(const Rig& ideal_rig, const std::vector<int>& cameras,
                                        double margin_px, double max_range_m);

/// Sum over channels of the variance in a (2r+1)^2 box around each pixel [grey levels^2].
[[nodiscard]] ImageF colour_variance(const MatchImage& image, int radius);

struct InterestPoint {
  int slot = 0;  ///< index into SectorMaps::cameras
  int x = 0;     ///< rectified pixel [px]
  int y = 0;
  float variance = 0.f;  ///< [grey levels^2]
};

/// Up to params.max_features strict local maxima of colour variance over all cameras, each on
/// a pixel its camera owns and at least `margin_px` inside the image; strongest first, or with
/// params.spread_cell_px, round-robin over cells (each cell's strongest first).
[[nodiscard]] std::vector<InterestPoint> pick_interest_points(const std::vector<MatchImage>& images,
                                                              const SectorMaps& sectors,
                                                              const StereoParams& params,
                                                              int margin_px);

/// A picture of the assignment: the used cameras' images side by side, each pixel tinted by
/// its owner (red, green, blue for the first three cameras), grey where the image is empty.
[[nodiscard]] ImageU8 sector_picture(const SectorMaps& sectors,
                                     const std::vector<ImageU8>& rectified_rgb);

}  // namespace evg::mapper

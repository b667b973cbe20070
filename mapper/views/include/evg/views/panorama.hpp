#pragma once
// Cylindrical panoramas of a coloured grid, ray-cast through its opaque cells, and runthroughs
// (a panorama per standpoint along the traverse, as PNG frames and an animated GIF).
#include <string>
#include <vector>

#include "evg/core/image.hpp"
#include "evg/core/progress.hpp"
#include "evg/views/views.hpp"

namespace evg::mapper {

struct PanoramaOptions {
  int width = 720;                     ///< [px]
  int height = 300;                    ///< [px]
  double hfov_rad = 3.14159265358979;  ///< horizontal field, centred on the heading [rad]
  double vfov_rad = 1.2566370614359;   ///< vertical field, level-centred (72 degrees) [rad]
  double max_range_m = 20.0;           ///< rays stop here [m]
  Rgb8 background = kNoCellColour;     ///< where a ray meets no opaque cell
  Rgb8 uncoloured = kUnpaintedColour;  ///< an opaque cell no image painted
  void validate() const;               ///< throws evg::InputError naming the field
};

/// Column c looks at azimuth hfov/2 - (c + 0.5) hfov / width from the heading (left to right);
/// row r at height tan(vfov/2) (1 - 2 (r + 0.5) / height) on the unit cylinder.
[[nodiscard]] ImageU8 render_panorama(const ColouredGrid& grid, const Standpoint& at,
                                      const PanoramaOptions& options);

struct RunthroughResult {
  std::vector<std::string> frames;  ///< PNG paths, in order
  std::string gif;                  ///< the animated GIF's path
};

/// Renders a panorama per standpoint into `dir` (frame_000.png ...) and `dir`/runthrough.gif,
/// building the directory under a staging name and renaming it when complete.
RunthroughResult write_runthrough(const ColouredGrid& grid,
                                  const std::vector<Standpoint>& standpoints,
                                  const PanoramaOptions& options, const std::string& dir,
                                  double frames_per_second = 4.0, const ProgressFn& progress = {});

}  // namespace evg::mapper

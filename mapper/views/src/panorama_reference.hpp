#pragma once
// The plain panorama that tests hold render_panorama() to; private to evg::views.
#include "evg/views/panorama.hpp"

namespace evg::mapper {

/// Reference: each pixel's ray walked cell by cell (tests hold render_panorama to it).
[[nodiscard]] ImageU8 render_panorama_reference(const ColouredGrid& grid, const Standpoint& at,
                                                const PanoramaOptions& options);

}  // namespace evg::mapper

#pragma once
// Colour projection: the plain images painted onto the opaque cells of an evidence grid, with
// visibility through the grid, and the per-cell colour mean and variance across images.
//
// A cell receives an image's colour only where it is the first opaque cell along the pixel's
// ray. The fast kernel (project_colours) splats each exposed opaque cell into a z-buffer per
// image; the reference (project_colours_reference) walks every pixel's ray with
// evg::walk_segment. Each image contributes one sample per cell: the mean of the pixels that
// cell won, so a near cell covering many pixels does not outweigh the other views.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "evg/core/camera.hpp"
#include "evg/core/grid.hpp"
#include "evg/core/image.hpp"
#include "evg/core/progress.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/grid_io.hpp"

namespace evg::mapper {

/// One image to paint from: its camera, where it was, and its pixels (RGB, 8-bit).
struct ColourSource {
  std::string view_id;
  io::ViewKind kind = io::ViewKind::kGround;
  CameraModel camera;
  Pose T_world_camera = Pose::Identity();
  ImageU8 image;
};

/// Which of a data set's plain images to load.
struct ColourSourceSelection {
  std::vector<std::string> view_ids;  ///< ground views to use; empty: all of them
  bool include_overhead = true;       ///< also load the overhead views
  /// Also load the training views (docs/dataset.md) of the chosen ground views' stops.
  bool include_training = true;
};

/// Reads the plain images of the selected views, colour-corrected by the data set's
/// `colour_gamma` when it has them. Throws evg::InputError for an unknown view
/// id or a view without plain images, evg::IoError for an unreadable image.
[[nodiscard]] std::vector<ColourSource> load_colour_sources(const io::Dataset& dataset,
                                                            const ColourSourceSelection& selection,
                                                            const ProgressFn& progress = {});

struct ColourOptions {
  float opaque_above = kOccupiedAbove;  ///< log-odds above which a cell is opaque (upper threshold)
  int pixel_stride = 1;                 ///< paint from every n-th pixel in x and in y
  double near_m = 0.02;                 ///< cells nearer a camera than this are not painted [m]
  double max_range_m = 30.0;            ///< cells farther than this are not painted [m]
  bool include_overhead = true;         ///< paint from the overhead sources too
  bool include_training = true;         ///< paint from the training-camera sources too
  void validate() const;                ///< throws evg::InputError naming the field
};

/// Running colour statistics of one cell (Welford), linear RGB in [0, 1].
struct CellColourStats {
  std::uint32_t count = 0;  ///< images that painted the cell
  std::array<float, 3> mean{0, 0, 0};
  std::array<float, 3> m2{0, 0, 0};  ///< sum of squared deviations from the mean
  void add(const std::array<float, 3>& rgb);
  /// Mean over the channels of the sample variance [(grey levels)^2]; 0 below two samples.
  [[nodiscard]] double variance_grey2() const;
};

/// Colour statistics of the exposed opaque cells of one grid: only those can be first along a
/// ray. Sorted by linear cell index.
struct CellColours {
  GridSpec spec;
  std::vector<std::uint32_t> cells;    ///< linear index of each exposed opaque cell, increasing
  std::vector<CellColourStats> stats;  ///< same order as cells
  std::size_t opaque_cells = 0;        ///< every opaque cell, exposed or not
  std::size_t rays = 0;                ///< pixels sampled over all images
  std::size_t rays_hit = 0;            ///< of those, pixels that landed on a cell
  /// Index into cells of a linear cell index, or -1.
  [[nodiscard]] std::ptrdiff_t find(std::uint32_t linear) const;
};

/// The exposed opaque cells: opaque, with a face neighbour that is not (outside the grid counts
/// as not opaque). Sorted by linear index.
[[nodiscard]] std::vector<std::uint32_t> exposed_opaque_cells(const DenseGrid<float>& log_odds,
                                                              float opaque_above,
                                                              std::size_t* opaque_count = nullptr);

/// Fast kernel: z-buffer splatting of exposed cells, images in parallel, merged in image order
/// (deterministic).
[[nodiscard]] CellColours project_colours(const DenseGrid<float>& log_odds,
                                          const std::vector<ColourSource>& sources,
                                          const ColourOptions& options,
                                          const ProgressFn& progress = {});

struct ColourScore {
  double mean_variance = 0.0;     ///< average over scored cells of their variance [grey levels^2]
  std::size_t cells_scored = 0;   ///< cells painted by at least two images
  std::size_t cells_painted = 0;  ///< cells painted by at least one image
  double hit_fraction = 0.0;      ///< sampled pixels that landed on a cell
};

/// The colour-variance score (the learning criterion's core).
[[nodiscard]] ColourScore score_colours(const CellColours& colours);

/// How well a coloured grid predicts images it was not painted from (the training camera's):
/// each sampled pixel against the mean colour of the first opaque cell along its ray.
struct ImagePrediction {
  double mean_error_grey2 = 0.0;  ///< over predicted pixels, mean over channels of the squared
                                  ///< difference pixel - cell mean [grey levels^2]
  /// Over every sampled pixel: the squared error where predicted, else the squared distance
  /// from its image's mean colour (what predicting nothing but that mean would score)
  /// [grey levels^2]. Below the images' variance only where the grid predicts better.
  double mean_cost_grey2 = 0.0;
  std::size_t pixels = 0;     ///< sampled pixels of the predicted images
  std::size_t predicted = 0;  ///< of those, landing on a cell `colours` painted
  [[nodiscard]] double predicted_fraction() const {
    return pixels ? double(predicted) / double(pixels) : 0.0;
  }
};

/// Predicts every image of `sources` from `colours` (painted from other images of the same
/// grid with the same options; project_colours): a pixel whose ray meets no opaque cell, or an
/// unpainted one, is not predicted. Ray casting as project_colours; deterministic. Throws
/// evg::ShapeError when `colours` belongs to another grid.
[[nodiscard]] ImagePrediction predict_images(const DenseGrid<float>& log_odds,
                                             const CellColours& colours,
                                             const std::vector<ColourSource>& sources,
                                             const ColourOptions& options);

/// The painted cells as the on-disk companion (8-bit mean colour, variance [grey levels^2]).
[[nodiscard]] io::SparseColours to_sparse_colours(const CellColours& colours);

}  // namespace evg::mapper

#pragma once
// Reading what `evgrid score` judges: an evidence grid (and its colour companion, if any)
// and the truth of a data set, checked to share one shape.
#include <optional>
#include <string>

#include "evg/core/grid.hpp"
#include "evg/core/progress.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/metrics/grid_score.hpp"

namespace evg::metrics {

/// The colour companion of a grid file (one rule, in evg::io).
using io::colour_companion_path;

struct ScoreInputs {
  std::string grid_path, dataset_dir;
  double floor_z = 0.0;  ///< [m]
  /// Median height of the ground views' reported rig poses above floor_z [m]; nullopt when
  /// the data set has no ground view.
  std::optional<double> rig_height_m;
  DenseGrid<std::uint8_t> classes;                ///< CellClass per cell
  DenseGrid<std::uint8_t> truth;                  ///< TruthFlags per cell
  std::optional<io::SparseColours> grid_colours;  ///< when the companion file exists
  std::optional<io::SparseColours> albedo;        ///< true albedo, read when grid_colours is
};

/// Reads and classifies GRID against DATASET's truth. Throws IoError (missing, corrupt or
/// truncated files, naming the path), InputError (bad data set JSON) or ShapeError (the grid,
/// the truth, the data set's grid and the colour files must share one GridSpec).
[[nodiscard]] ScoreInputs load_score_inputs(const std::string& grid_path,
                                            const std::string& dataset_dir,
                                            const Thresholds& thresholds,
                                            const ProgressFn& progress = {});

/// Colour error of correctly occupied observed cells (truth occupied and observed, grid
/// occupied) that have both a grid colour and a true albedo.
[[nodiscard]] ColourScore score_colours(const DenseGrid<std::uint8_t>& classes,
                                        const DenseGrid<std::uint8_t>& truth,
                                        const io::SparseColours& grid_colours,
                                        const io::SparseColours& albedo);

/// The ground views' median rig height above floor_z [m], nullopt without ground views.
[[nodiscard]] std::optional<double> rig_height_above_floor(const io::Dataset& dataset);

/// score_classes() plus the colour score (when the grid carries colour), the traversable
/// floor (when params.robot is set) and provenance.
[[nodiscard]] GridScore score(const ScoreInputs& inputs, const ScoreParams& params,
                              const ProgressFn& progress = {});

}  // namespace evg::metrics

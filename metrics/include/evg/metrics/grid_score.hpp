#pragma once
// Scores of an evidence grid against the true occupancy (docs/metrics.md). Cells are
// classified by the Two Thresholds and scored where the truth marks them observed, overall
// ("all") and per height band above the floor.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/progress.hpp"
#include "evg/metrics/traversable.hpp"

namespace evg::metrics {

/// Cells whose centre lies at a height h above floor_z with min <= h < max.
struct HeightBand {
  std::string name;
  double min_height_m = 0.0;  ///< inclusive [m above floor_z]
  double max_height_m = 0.0;  ///< exclusive [m above floor_z]
};

/// mouse 0-0.15 m, knee 0.15-0.8 m, eye 0.8-2.0 m.
[[nodiscard]] std::vector<HeightBand> default_bands();

struct ScoreParams {
  Thresholds thresholds;                            ///< log-odds Two Thresholds
  std::vector<HeightBand> bands = default_bands();  ///< scored besides "all"
  std::optional<RobotParams> robot;                 ///< the traversable floor, when set
  void validate() const;  ///< throws InputError (bad thresholds, empty or repeated band names)
};

/// Observed cells counted by truth x prediction, and the within-one-cell matches.
struct CellCounts {
  std::uint64_t occupied_called_occupied = 0;  ///< true occupied
  std::uint64_t occupied_called_unknown = 0;   ///< missed
  std::uint64_t occupied_called_empty = 0;     ///< false free
  std::uint64_t free_called_occupied = 0;      ///< false occupied
  std::uint64_t free_called_unknown = 0;
  std::uint64_t free_called_empty = 0;  ///< true empty
  /// Predicted occupied cells within one cell (26-neighbourhood) of a truly occupied cell.
  std::uint64_t predicted_near_true = 0;
  /// Truly occupied cells with a predicted occupied cell within one cell.
  std::uint64_t true_near_predicted = 0;

  [[nodiscard]] std::uint64_t observed() const;
  [[nodiscard]] std::uint64_t truly_occupied() const;
  [[nodiscard]] std::uint64_t truly_free() const;
  [[nodiscard]] std::uint64_t predicted_occupied() const;
  [[nodiscard]] std::uint64_t predicted_empty() const;
  [[nodiscard]] std::uint64_t predicted_unknown() const;
  CellCounts& operator+=(const CellCounts& o);
};

/// Ratios of CellCounts; each is nullopt exactly when its denominator is zero.
[[nodiscard]] std::optional<double> occupied_precision(const CellCounts& c);
[[nodiscard]] std::optional<double> occupied_recall(const CellCounts& c);
[[nodiscard]] std::optional<double> occupied_f1(const CellCounts& c);
[[nodiscard]] std::optional<double> occupied_precision_tol1(const CellCounts& c);
[[nodiscard]] std::optional<double> occupied_recall_tol1(const CellCounts& c);
[[nodiscard]] std::optional<double> occupied_f1_tol1(const CellCounts& c);
[[nodiscard]] std::optional<double> occupied_iou(const CellCounts& c);
[[nodiscard]] std::optional<double> empty_precision(const CellCounts& c);
[[nodiscard]] std::optional<double> empty_recall(const CellCounts& c);
[[nodiscard]] std::optional<double> empty_f1(const CellCounts& c);
[[nodiscard]] std::optional<double> empty_iou(const CellCounts& c);
[[nodiscard]] std::optional<double> unknown_fraction(const CellCounts& c);
[[nodiscard]] std::optional<double> false_free_rate(const CellCounts& c);

/// Distances [m] of a set of cells to the nearest cell of another set (nearest-rank
/// percentiles). All nullopt when the set is empty or the other set has no cell at all.
struct DistanceStats {
  std::uint64_t count = 0;  ///< cells measured
  std::optional<double> mean_m, median_m, p95_m, max_m;
};

struct BandScore {
  std::string name;
  std::optional<HeightBand> band;  ///< nullopt for "all"
  CellCounts counts;
  DistanceStats accuracy;      ///< predicted occupied -> nearest truly occupied
  DistanceStats completeness;  ///< truly occupied -> nearest predicted occupied
};

/// Colour of correctly occupied cells against the true albedo [grey levels of 255].
struct ColourScore {
  std::uint64_t compared = 0;        ///< correctly occupied cells with both colours
  std::uint64_t without_colour = 0;  ///< correctly occupied cells the grid gave no colour
  std::uint64_t without_albedo = 0;  ///< correctly occupied cells with no true albedo
  std::optional<std::array<double, 3>> mean_abs_rgb, rms_rgb;
  std::optional<double> mean_abs, rms;  ///< over all three channels
};

struct GridScore {
  GridSpec spec;
  double floor_z = 0.0;  ///< [m]
  Thresholds thresholds;
  std::uint64_t cells = 0;           ///< in the grid
  std::uint64_t truly_occupied = 0;  ///< anywhere, observed or not
  std::vector<BandScore> bands;      ///< "all" first, then ScoreParams::bands in order
  std::optional<ColourScore> colour;
  std::optional<TraversableScore> traversable;  ///< when ScoreParams::robot was set
  std::string grid_path, dataset_dir;           ///< provenance, for the JSON
};

/// The Two Thresholds applied to every cell: a grid of CellClass values.
[[nodiscard]] DenseGrid<std::uint8_t> classify(const DenseGrid<float>& evidence,
                                               const Thresholds& thresholds);

/// Scores classes (from classify()) against a truth grid of TruthFlags. Throws ShapeError
/// when the grids differ in shape. Deterministic: all sums are integer.
[[nodiscard]] GridScore score_classes(const DenseGrid<std::uint8_t>& classes,
                                      const DenseGrid<std::uint8_t>& truth, double floor_z,
                                      const ScoreParams& params, const ProgressFn& progress = {});

}  // namespace evg::metrics

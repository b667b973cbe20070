#pragma once
// Probability along a ray -> a cone of log-odds evidence (docs/sensor-model.md).
// The backbone along the ray is the probability curve convolved with the geometric range
// uncertainty sigma_r = range_sigma_px r^2 / (f b); the cross-section sweeps it sideways; the
// cone is its rotation about the ray. rasterise_cone() is the fast kernel (slices along the
// ray's major axis, tabulated backbone); rasterise_cone_reference() the plain one it is tested
// against (every cell of the cone's bounding box, analytic backbone).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/match_curve.hpp"
#include "evg/core/rig.hpp"
#include "evg/evidence/sensor_model.hpp"

namespace evg::mapper {

/// What range uncertainty needs of a camera: its focal length and its stereo baseline.
struct RayGeometry {
  double focal_px = 554.0;   ///< interest camera's focal length [px]
  double baseline_m = 0.12;  ///< mean distance to the rig's other cameras [m]
};

/// Per rig camera. Throws evg::ShapeError for a rig of fewer than two cameras.
[[nodiscard]] std::vector<RayGeometry> ray_geometry(const Rig& rig);

/// One significant hypothesis: its range, posterior probability and range sigma.
struct RangePeak {
  double range = 0;        ///< [m]
  double probability = 0;  ///< [1]
  double sigma = 0;        ///< [m]
};

/// A ray ready to rasterise.
struct EvidenceRay {
  Vec3 origin_world{0, 0, 0};
  Vec3 direction_world{1, 0, 0};  ///< unit
  double tan_half_angle = 0;      ///< cone half angle, tangent
  std::vector<RangePeak> peaks;   ///< sorted by range
  double t_begin = 0;             ///< evidence starts here along the ray [m]
  double t_end = 0;               ///< and ends here [m]
  /// No empty evidence beyond this range [m] (the consistency pass sets it).
  double empty_end = std::numeric_limits<double>::infinity();
  [[nodiscard]] bool empty() const { return peaks.empty() || !(t_end > t_begin); }
};

/// Hypotheses either side of the best one that belong to its dip of the cost curve (the
/// matcher's +-2-pixel search makes neighbouring hypotheses share one surface).
inline constexpr std::size_t kPeakHalfWidth = 2;

/// The curve's uniqueness: its lowest cost outside the best hypothesis's peak over the best
/// cost, minus 1 (infinite when nothing lies outside, or the best cost is 0; 0 without a best).
[[nodiscard]] double uniqueness(const RangedFeature& feature);

/// Builds the ray from a feature and its posterior; hypotheses below 1e-4 of the largest
/// probability are dropped. Returns an empty ray when the feature is skipped
/// (min_peak_probability, max_range_m).
[[nodiscard]] EvidenceRay make_evidence_ray(const RangedFeature& feature,
                                            const std::vector<double>& probability,
                                            const RayGeometry& geometry, const SensorModel& model);

/// The backbone at range t [m]: the occupied (>= 0) and empty (>= 0) log-odds components,
/// before the cross-section weights them.
struct BackboneSample {
  double occupied = 0;
  double empty = 0;
};
[[nodiscard]] BackboneSample backbone_at(const EvidenceRay& ray, double t,
                                         const SensorModel& model);

/// Lateral weight in [0, 1] at distance rho [m] from the axis for half width w [m], edge e [m].
[[nodiscard]] inline double lateral_weight(double rho, double half_width, double edge) {
  if (rho <= half_width) return 1.0;
  const double x = 1.0 - (rho - half_width) / edge;
  return x > 0 ? x : 0.0;
}

/// Log-odds to add to one cell.
struct CellEvidence {
  std::uint32_t cell;  ///< linear index in the grid
  float log_odds;
};

/// Appends the cone's nonzero cells to `out` (each cell once). Fast kernel.
void rasterise_cone(const EvidenceRay& ray, const SensorModel& model, const GridSpec& spec,
                    std::vector<CellEvidence>& out);

/// Occupied support is counted in steps of 1 / kSupportSteps log-odds, saturating at 255 steps.
inline constexpr double kSupportSteps = 16.0;

/// Adds the evidence in order, keeping every cell within [-clamp, clamp]. With `support`
/// (of the grid's shape), also sums each positive addition there (the cell's occupied support).
void apply_evidence(DenseGrid<float>& grid, const std::vector<CellEvidence>& evidence, float clamp,
                    DenseGrid<std::uint8_t>* support = nullptr);

/// Contested cells are not free: a cell whose occupied support reaches `min_support`
/// [log-odds] keeps log-odds >= 0 however many rays passed through it (a leaf, the partly
/// occupied cell at a surface). Returns the number of cells raised.
std::size_t keep_contested_cells(DenseGrid<float>& grid, const DenseGrid<std::uint8_t>& support,
                                 double min_support);

}  // namespace evg::mapper

#include "evg/evidence/consistency.hpp"

#include <algorithm>
#include <limits>

#include "evg/core/grid_walk.hpp"

namespace evg::mapper {
namespace {

const RangePeak& most_probable(const EvidenceRay& ray) {
  return *std::max_element(
      ray.peaks.begin(), ray.peaks.end(),
      [](const RangePeak& a, const RangePeak& b) { return a.probability < b.probability; });
}

// Largest first-pass log-odds on the axis between ranges t0 and t1 [m].
float max_on_axis(const DenseGrid<float>& grid, const EvidenceRay& ray, double t0, double t1) {
  float best = -std::numeric_limits<float>::infinity();
  walk_segment(grid.spec(), ray.origin_world + t0 * ray.direction_world,
               ray.origin_world + t1 * ray.direction_world,
               [&](const CellIndex& c, double, double) {
                 best = std::max(best, grid.at(c));
                 return true;
               });
  return best;
}

// Range of the first cell on the axis in [t0, t1] above `threshold`, or +infinity.
double first_above(const DenseGrid<float>& grid, const EvidenceRay& ray, double t0, double t1,
                   float threshold) {
  double hit = std::numeric_limits<double>::infinity();
  walk_segment(grid.spec(), ray.origin_world + t0 * ray.direction_world,
               ray.origin_world + t1 * ray.direction_world,
               [&](const CellIndex& c, double t_enter, double) {
                 if (grid.at(c) <= threshold) return true;
                 hit = t0 + t_enter;
                 return false;
               });
  return hit;
}

}  // namespace

RayConsistency check_consistency(const DenseGrid<float>& first_pass, const SensorModel& model,
                                 EvidenceRay& ray) {
  if (ray.empty()) return RayConsistency::kDropped;
  const RangePeak peak = most_probable(ray);
  const double s = first_pass.spec().cell_size;
  const double half = std::max(peak.sigma, 0.5 * s);
  // What the other rays put there: the first pass holds this ray's own peak too.
  const double own = backbone_at(ray, peak.range, model).occupied;
  const double at_peak =
      double(max_on_axis(first_pass, ray, peak.range - half, peak.range + half)) - own;
  // A peak outside the grid cannot be checked: nothing was seen there either way.
  if (at_peak != -std::numeric_limits<float>::infinity()) {
    if (at_peak < model.consistency_free_log_odds) {
      ray = EvidenceRay();
      return RayConsistency::kDropped;
    }
    // A peak the other views do not confirm may still be right, but must not carve.
    if (at_peak < model.consistency_confirm_log_odds) {
      ray.empty_end = ray.t_begin;
      return RayConsistency::kUnconfirmed;
    }
  }
  const double margin_end = peak.range - model.empty_margin_sigmas * peak.sigma - s;
  if (!(margin_end > ray.t_begin)) return RayConsistency::kKept;
  const double hit = first_above(first_pass, ray, ray.t_begin, margin_end,
                                 float(model.consistency_occupied_log_odds));
  if (hit == std::numeric_limits<double>::infinity()) return RayConsistency::kKept;
  ray.empty_end = hit;
  return RayConsistency::kTruncated;
}

}  // namespace evg::mapper

// Correspondences for self-calibration: the distinctive matched features of one view, re-found
// in every other camera by a 2-D sub-pixel search around the projection of their best range.
// The matcher's 1-D track cannot say where off the track the match lies; this search can.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "evg/calibrate/self_calibration.hpp"

namespace evg::mapper {
namespace {

/// Sub-pixel position of the feature's match in slot `sb` near `nominal`; false if none.
bool search_match(const MatchView& view, const MatchSetup& setup, int sa, int ax, int ay, int sb,
                  const Vec2& nominal, int radius, Vec2& found) {
  const MatchImage& b = view.images[sb];
  const int w = setup.window.radius;
  const int cx = int(std::lround(nominal.x())), cy = int(std::lround(nominal.y()));
  if (cx - radius - w < 0 || cy - radius - w < 0 || cx + radius + w >= b.width ||
      cy + radius + w >= b.height)
    return false;
  const int side = 2 * radius + 1;
  std::vector<double> costs(std::size_t(side * side));
  int best = 0;
  for (int oy = -radius; oy <= radius; ++oy)
    for (int ox = -radius; ox <= radius; ++ox) {
      const int i = (oy + radius) * side + (ox + radius);
      costs[i] = window_cost(view, setup, sa, ax, ay, sb, cx + ox, cy + oy);
      if (costs[i] < costs[best]) best = i;
    }
  const int bx = best % side, by = best / side;
  if (bx == 0 || by == 0 || bx == side - 1 || by == side - 1) return false;  // not a minimum
  auto at = [&](int x, int y) { return costs[std::size_t(y * side + x)]; };
  const double dx = parabola_vertex(at(bx - 1, by), at(bx, by), at(bx + 1, by));
  const double dy = parabola_vertex(at(bx, by - 1), at(bx, by), at(bx, by + 1));
  found = Vec2(cx + bx - radius + dx, cy + by - radius + dy);
  return true;
}

}  // namespace

std::vector<RigCorrespondence> find_correspondences(const Rig& rig, const MatchView& view,
                                                    const MatchSetup& setup,
                                                    const std::vector<RangedFeature>& features,
                                                    const Pose& T_world_rig, double floor_z,
                                                    const SelfCalibrationParams& params) {
  // Cheap matches (costs scale with the scene's contrast, so the bar is the view's own quantile),
  // most distinctive first: best cost far below the best cost at other ranges.
  std::vector<float> best_costs;
  for (const RangedFeature& f : features)
    if (f.best >= 0) best_costs.push_back(f.costs[f.best]);
  if (best_costs.empty()) return {};
  const auto q =
      best_costs.begin() + std::ptrdiff_t((best_costs.size() - 1) * params.cost_quantile);
  std::nth_element(best_costs.begin(), q, best_costs.end());
  const float max_cost = *q;
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const RangedFeature& f = features[i];
    if (f.best < 0 || !(f.costs[f.best] <= max_cost)) continue;
    const double ratio = f.costs[f.best] / std::max(runner_up_cost(f, 3), 1e-9);
    if (ratio <= params.distinct_ratio) ranked.emplace_back(ratio, i);
  }
  std::sort(ranked.begin(), ranked.end());
  if (int(ranked.size()) > params.features_per_view) ranked.resize(params.features_per_view);

  const Pose T_rig_world = T_world_rig.inverse();
  std::vector<RigCorrespondence> out;
  for (const auto& [ratio, i] : ranked) {
    const RangedFeature& f = features[i];
    const auto slot_it = std::find(view.cameras.begin(), view.cameras.end(), f.camera);
    const int sa = int(slot_it - view.cameras.begin());
    const int ax = int(std::lround(f.pixel.x())), ay = int(std::lround(f.pixel.y()));
    const Vec3 p_world = f.origin_world + double(f.best_range()) * f.direction_world;
    RigCorrespondence c;
    c.cameras.push_back(f.camera);
    c.raw_pixels.push_back(rig.cameras[f.camera].model.raw_pixel_of_ideal(f.pixel));
    c.p_rig = T_rig_world * p_world;
    if (std::abs(p_world.z() - floor_z) < params.floor_band_m) {
      // Height above the floor of a rig-frame point p: up . (R p + t) - floor_z.
      c.on_floor = true;
      c.floor_normal_rig = T_world_rig.linear().row(2).transpose();
      c.floor_offset_m = T_world_rig.translation().z() - floor_z;
    }
    bool all_found = true;
    for (int sb = 0; sb < int(view.cameras.size()) && all_found; ++sb) {
      if (sb == sa) continue;
      const auto nominal = view.models[sb].project(view.T_world_camera[sb].inverse() * p_world);
      Vec2 found;
      all_found = nominal && search_match(view, setup, sa, ax, ay, sb, *nominal,
                                          params.search_radius_px, found);
      if (!all_found) break;
      c.cameras.push_back(view.cameras[sb]);
      c.raw_pixels.push_back(rig.cameras[view.cameras[sb]].model.raw_pixel_of_ideal(found));
    }
    if (all_found) out.push_back(std::move(c));
  }
  return out;
}

}  // namespace evg::mapper

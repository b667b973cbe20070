#pragma once
// Analytic evidence grids for registration tests and benchmarks: a floor, walls and boxes as a signed
// distance, turned into log-odds as a sensor would leave them (a peak at the surface, empty
// in front, unknown deep inside), evaluated at every cell centre of a grid whose world holds
// the scene moved by T_world_scene.
#include <algorithm>
#include <cmath>
#include <vector>

#include "evg/core/grid.hpp"

namespace evg::test {

struct Box {
  Vec3 lo, hi;
};

/// 128 x 128 x 32 cells of the real maps' 2 cm: 2.56 x 2.56 x 0.64 m.
inline GridSpec small_room_spec() {
  GridSpec s;
  s.dims = {128, 128, 32};
  s.cell_size = 0.02;
  s.origin = {0.0, 0.0, -0.04};
  return s;
}

/// Signed distance to a union of boxes [m], negative inside.
inline double box_sdf(const std::vector<Box>& boxes, const Vec3& p) {
  double best = 1e9;
  for (const Box& b : boxes) {
    const Vec3 c = 0.5 * (b.lo + b.hi), h = 0.5 * (b.hi - b.lo);
    const Vec3 q = (p - c).cwiseAbs() - h;
    const double outside = q.cwiseMax(0.0).norm();
    const double inside = std::min(q.maxCoeff(), 0.0);
    best = std::min(best, outside + inside);
  }
  return best;
}

/// Log-odds of a cell whose centre lies `d` from the nearest surface, cell size `s`.
inline float evidence_of_distance(double d, double s) {
  if (d < -2.0 * s) return 0.0f;  // inside a solid: never seen
  const double peak = 3.0 * std::exp(-d * d / (2.0 * 0.6 * s * 0.6 * s));
  const double empty = d > 0 ? 2.0 * std::clamp((d - 0.5 * s) / (1.5 * s), 0.0, 1.0) : 0.0;
  return float(peak - empty);
}

/// The scene's evidence in a grid of `spec`, the scene moved by `T_world_scene`; cells farther
/// than `seen_radius_m` from `seen_centre` (scene frame) are left unknown.
inline DenseGrid<float> evidence_grid(const GridSpec& spec, const std::vector<Box>& boxes,
                                      const Pose& T_world_scene,
                                      const Vec3& seen_centre = Vec3::Zero(),
                                      double seen_radius_m = 1e9) {
  DenseGrid<float> g(spec, 0.0f);
  const Pose T_scene_world = T_world_scene.inverse();
  for (int k = 0; k < spec.dims.z(); ++k)
    for (int j = 0; j < spec.dims.y(); ++j)
      for (int i = 0; i < spec.dims.x(); ++i) {
        const Vec3 p = T_scene_world * spec.centre({i, j, k});
        if ((p - seen_centre).norm() > seen_radius_m) continue;
        g.at({i, j, k}) = evidence_of_distance(box_sdf(boxes, p), spec.cell_size);
      }
  return g;
}

}  // namespace evg::test

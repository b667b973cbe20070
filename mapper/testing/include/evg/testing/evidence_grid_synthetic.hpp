#pragma once
// Analytic evidence grids for registration tests and benchmarks: a floor, walls and boxes as a
// signed distance, turned into log-odds as a sensor would leave them (a peak at the surface, empty
// in front, unknown deep inside), evaluated at every cell centre of a grid whose world holds
// the scene moved by T_world_scene.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "evg/core/grid.hpp"
#include "evg/core/pose.hpp"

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

/// A floor, two walls meeting in a corner and five boxes of different sizes, at odd positions
/// so that their faces fall at every offset within a cell; about 2.4 m across.
inline std::vector<Box> corner_room() {
  std::vector<Box> boxes = {{{-10, -10, -1}, {10, 10, 0}},    {{0.4, 0.4, 0}, {0.5, 4.7, 1.1}},
                            {{0.4, 4.6, 0}, {4.7, 4.7, 1.1}}, {{1.5, 1.2, 0}, {2.1, 1.6, 0.5}},
                            {{3.0, 2.5, 0}, {3.4, 3.3, 0.8}}, {{2.2, 3.5, 0}, {2.5, 3.8, 0.3}},
                            {{3.8, 1.0, 0}, {4.0, 1.2, 1.1}}};
  for (Box& b : boxes) {
    b.lo = 0.5 * b.lo + Vec3(0.013, 0.007, 0.0);
    b.hi = 0.5 * b.hi + Vec3(0.013, 0.007, 0.0);
  }
  return boxes;
}

/// The corner room's known answer: 5 cm and 3 degrees, turning about its middle.
inline Pose corner_room_move() {
  const Vec3 centre(1.28, 1.28, 0.3);
  Pose R = Pose::Identity();
  R.linear() = Eigen::AngleAxisd(3 * 3.14159265358979323846 / 180, Vec3(0.2, 0.3, 1.0).normalized())
                   .toRotationMatrix();
  Pose T = Eigen::Translation3d(centre) * R * Eigen::Translation3d(-centre);
  T.translation() += Vec3(0.03, -0.035, 0.0166);
  return T;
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

/// Points on the surface of a union of boxes (faces buried in another box left out) inside
/// `spec`: `per_face` uniform draws on every face, each moved by `T` and scattered by `noise_m`
/// (a stereo hit's error, the same on both sides of a surface). Deterministic for a seed.
inline std::vector<Vec3> surface_points(const std::vector<Box>& boxes, const GridSpec& spec,
                                        const Pose& T, double noise_m, unsigned seed,
                                        int per_face) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, noise_m > 0 ? noise_m : 1.0);
  auto scatter = [&] { return noise_m > 0 ? Vec3(n(rng), n(rng), n(rng)) : Vec3::Zero(); };
  const Vec3 lo = spec.origin, hi = spec.max_corner();
  std::vector<Vec3> out;
  for (const Box& b : boxes)
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side)
        for (int k = 0; k < per_face; ++k) {
          Vec3 p;
          for (int a = 0; a < 3; ++a) p[a] = b.lo[a] + u(rng) * (b.hi[a] - b.lo[a]);
          p[axis] = side ? b.hi[axis] : b.lo[axis];
          if (std::abs(box_sdf(boxes, p)) > 1e-9) continue;
          if (!((p.array() > lo.array()).all() && (p.array() < hi.array()).all())) continue;
          out.push_back(T * (p + scatter()));
        }
  return out;
}

}  // namespace evg::test

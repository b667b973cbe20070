#pragma once
// Amanatides-Woo traversal of the cells a segment crosses, clipped to the grid.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "evg/core/grid.hpp"

namespace evg {

/// Clips the ray from + t dir (unit dir), t in [0, length], to the grid box: false if it
/// misses, else the clipped [t0, t1].
inline bool clip_segment_to_grid(const GridSpec& spec, const Vec3& from, const Vec3& dir,
                                 double length, double& t0, double& t1) {
  t0 = 0.0;
  t1 = length;
  const Vec3 lo = spec.origin, hi = spec.max_corner();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-15) {
      if (from[a] < lo[a] || from[a] >= hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - from[a]) / dir[a], tb = (hi[a] - from[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

/// Where an Amanatides-Woo walk of a segment starts: the segment's span [t0, t1] clipped to the
/// grid, its first cell, and per axis the step (-1, 0, +1), the distance t of the next cell
/// face and the distance between faces (infinite along an axis the segment does not move on).
struct WalkStart {
  double t0 = 0, t1 = 0;
  CellIndex cell{0, 0, 0};
  int step[3] = {0, 0, 0};
  double t_max[3] = {0, 0, 0};
  double t_delta[3] = {0, 0, 0};
};

/// Sets up the walk of the segment from `from` to `to`; false if it has no length or misses
/// the grid. walk_segment and sim's walk_segment_linear both start here.
inline bool start_walk(const GridSpec& spec, const Vec3& from, const Vec3& to, WalkStart& w) {
  const Vec3 d = to - from;
  const double length = d.norm();
  if (!(length > 0)) return false;
  const Vec3 dir = d / length;
  if (!clip_segment_to_grid(spec, from, dir, length, w.t0, w.t1)) return false;
  const double s = spec.cell_size;
  w.cell = spec.cell_of(from + dir * (w.t0 + 1e-9));
  for (int a = 0; a < 3; ++a) w.cell[a] = std::clamp(w.cell[a], 0, spec.dims[a] - 1);
  for (int a = 0; a < 3; ++a) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (dir[a] > 0) {
      w.step[a] = 1;
      w.t_max[a] = (spec.origin[a] + (w.cell[a] + 1) * s - from[a]) / dir[a];
      w.t_delta[a] = s / dir[a];
    } else if (dir[a] < 0) {
      w.step[a] = -1;
      w.t_max[a] = (spec.origin[a] + w.cell[a] * s - from[a]) / dir[a];
      w.t_delta[a] = -s / dir[a];
    } else {
      w.step[a] = 0;
      w.t_max[a] = inf;
      w.t_delta[a] = inf;
    }
  }
  return true;
}

/// Calls visit(cell, t_enter, t_exit) for each grid cell the segment from `from` to `to`
/// crosses, in order; t is the distance from `from` [m]. visit returns false to stop early.
/// Returns the number of cells visited.
template <class Visit>
int walk_segment(const GridSpec& spec, const Vec3& from, const Vec3& to, Visit&& visit) {
  WalkStart w;
  if (!start_walk(spec, from, to, w)) return 0;
  const double t1 = w.t1;
  CellIndex c = w.cell;
  const int* step = w.step;
  double* t_max = w.t_max;
  const double* t_delta = w.t_delta;
  int visited = 0;
  double t = w.t0;
  while (t < t1) {
    const int a =
        (t_max[0] < t_max[1]) ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    const double t_exit = std::min(t_max[a], t1);
    ++visited;
    if (!visit(static_cast<const CellIndex&>(c), t, t_exit)) break;
    t = t_max[a];
    c[a] += step[a];
    if (c[a] < 0 || c[a] >= spec.dims[a]) break;
    t_max[a] += t_delta[a];
  }
  return visited;
}

/// Linear index of the first cell with log-odds above `above` that the ray origin + t dir (unit
/// dir) meets with t_exit in [near_m, max_range_m], walked cell by cell; -1 if none. The plain
/// walk the colour and panorama references share (OpaqueBricks::first_opaque is the fast one).
inline std::int64_t first_cell_above(const DenseGrid<float>& grid, const Vec3& origin,
                                     const Vec3& dir, double near_m, double max_range_m,
                                     float above) {
  std::int64_t hit = -1;
  walk_segment(grid.spec(), origin, origin + dir * max_range_m,
               [&](const CellIndex& c, double, double t_exit) {
                 if (t_exit < near_m || !(grid.at(c) > above)) return true;
                 hit = std::int64_t(grid.spec().linear(c));
                 return false;
               });
  return hit;
}

}  // namespace evg

#pragma once
// Amanatides-Woo traversal of the cells a segment crosses, clipped to the grid.
#include <algorithm>
#include <cmath>
#include <limits>

#include "evg/core/grid.hpp"

namespace evg {

/// Calls visit(cell, t_enter, t_exit) for each grid cell the segment from `from` to `to`
/// crosses, in order; t is the distance from `from` [m]. visit returns false to stop early.
/// Returns the number of cells visited.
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

template <class Visit>
int walk_segment(const GridSpec& spec, const Vec3& from, const Vec3& to, Visit&& visit) {
  const Vec3 d = to - from;
  const double length = d.norm();
  if (!(length > 0)) return 0;
  const Vec3 dir = d / length;
  double t0, t1;
  if (!clip_segment_to_grid(spec, from, dir, length, t0, t1)) return 0;
  const double s = spec.cell_size;
  const Vec3 start = from + dir * (t0 + 1e-9);
  CellIndex c = spec.cell_of(start);
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(c[a], 0, spec.dims[a] - 1);
  int step[3];
  double t_max[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (dir[a] > 0) {
      step[a] = 1;
      t_max[a] = (spec.origin[a] + (c[a] + 1) * s - from[a]) / dir[a];
      t_delta[a] = s / dir[a];
    } else if (dir[a] < 0) {
      step[a] = -1;
      t_max[a] = (spec.origin[a] + c[a] * s - from[a]) / dir[a];
      t_delta[a] = -s / dir[a];
    } else {
      step[a] = 0;
      t_max[a] = inf;
      t_delta[a] = inf;
    }
  }
  int visited = 0;
  double t = t0;
  while (t < t1) {
    const int a = (t_max[0] < t_max[1]) ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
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

}  // namespace evg

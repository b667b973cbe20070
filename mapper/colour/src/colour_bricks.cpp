// Bricks of opaque cells and the two-level ray walk over them. The walk is its own, not
// evg::walk_segment, because it leaps whole empty bricks; first_cell_above is the plain walk
// that the tests hold it to.
#include "evg/colour/colour_bricks.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

namespace evg::mapper {
namespace {

int bricks_along(int cells) { return (cells + OpaqueBricks::kBrick - 1) / OpaqueBricks::kBrick; }

/// Bit mask of the opaque cells of brick (bi, bj, bk): word lz, bit lx + 8 ly.
OpaqueBricks::Mask brick_mask(const DenseGrid<float>& g, float thr, int bi, int bj, int bk) {
  const CellIndex d = g.spec().dims;
  const int B = OpaqueBricks::kBrick;
  const int i0 = bi * B, n = std::min(d.x(), i0 + B) - i0;
  const int j0 = bj * B, j1 = std::min(d.y(), j0 + B);
  const int k0 = bk * B, k1 = std::min(d.z(), k0 + B);
  OpaqueBricks::Mask m{};
  for (int k = k0; k < k1; ++k)
    for (int j = j0; j < j1; ++j) {
      const float* row = &g.at(CellIndex(i0, j, k));
      std::uint64_t bits = 0;
      for (int i = 0; i < n; ++i) bits |= std::uint64_t(row[i] > thr) << i;
      m[k - k0] |= bits << (8 * (j - j0));
    }
  return m;
}

/// A ray in cell units for the two-level walk: position q(t) = q0 + dq t, t in metres as
/// walk_segment measures it. Reciprocals are taken once per ray.
struct CellRay {
  Vec3 q0, dq;
  int step[3];
  double inv[3];    ///< 1 / dq (0 along an axis the ray does not move on)
  double delta[3];  ///< t between cell faces along each axis

  CellRay(const GridSpec& g, const Vec3& o, const Vec3& d, double inv_cell)
      : q0((o - g.origin) * inv_cell), dq(d * inv_cell) {
    for (int a = 0; a < 3; ++a) {
      step[a] = d[a] > 0 ? 1 : (d[a] < 0 ? -1 : 0);
      inv[a] = step[a] ? 1.0 / dq[a] : 0.0;
      delta[a] = step[a] ? std::abs(inv[a]) : std::numeric_limits<double>::infinity();
    }
  }
  /// Clips t in [0, length] to the grid box [0, dims) (as clip_segment_to_grid, without its
  /// divisions); false if the ray misses it.
  bool clip(const CellIndex& dims, double length, double& t0, double& t1) const {
    t0 = 0.0, t1 = length;
    for (int a = 0; a < 3; ++a) {
      if (step[a] == 0) {
        if (q0[a] < 0 || q0[a] >= dims[a]) return false;
        continue;
      }
      double ta = -q0[a] * inv[a], tb = (dims[a] - q0[a]) * inv[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    }
    return t0 < t1;
  }
  /// t at which the ray crosses the plane q[a] = face.
  [[nodiscard]] double face_t(int a, int face) const {
    return step[a] ? (face - q0[a]) * inv[a] : std::numeric_limits<double>::infinity();
  }
  /// t of the next face crossing from cell index `c` (of `size` cells) along axis a.
  [[nodiscard]] double next_face_t(int a, int c, int size) const {
    return face_t(a, (c + (step[a] > 0)) * size);
  }
  [[nodiscard]] int cell_at(int a, double t) const { return int(std::floor(q0[a] + dq[a] * t)); }
};

/// Axis of the nearest face crossing, with walk_segment's tie rule.
int argmin3(const double (&t)[3]) {
  return (t[0] < t[1]) ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
}

/// The cell through which the ray, at distance t, enters `brick` across its face on `axis`.
CellIndex entry_cell(const CellRay& r, const CellIndex& brick, int axis, double t) {
  const int B = OpaqueBricks::kBrick;
  CellIndex c;
  for (int a = 0; a < 3; ++a) {
    const int lo = brick[a] * B;
    c[a] =
        a == axis ? (r.step[a] > 0 ? lo : lo + B - 1) : std::clamp(r.cell_at(a, t), lo, lo + B - 1);
  }
  return c;
}

/// Cell-level walk inside one brick from `cell` at distance t: the linear index of the first
/// opaque cell (with t_exit >= near_m) or -1 once the ray leaves the brick or the segment.
std::int64_t walk_brick(const CellRay& r, const OpaqueBricks::Mask& mask, const CellIndex& brick,
                        const CellIndex& cell, double t, double t_end, double near_m,
                        const GridSpec& fine, double* t_enter) {
  const int B = OpaqueBricks::kBrick;
  int l[3];  // cell within the brick
  double t_max[3];
  for (int a = 0; a < 3; ++a) {
    l[a] = cell[a] - brick[a] * B;
    t_max[a] = r.next_face_t(a, cell[a], 1);
  }
  while (true) {
    const int a = argmin3(t_max);
    if (std::min(t_max[a], t_end) >= near_m && ((mask[l[2]] >> (l[0] + B * l[1])) & 1u)) {
      if (t_enter) *t_enter = t;
      return std::int64_t(fine.linear(brick * B + CellIndex(l[0], l[1], l[2])));
    }
    t = t_max[a];
    if (!(t < t_end)) return -1;
    l[a] += r.step[a];
    if (unsigned(l[a]) >= unsigned(B)) return -1;  // left the brick
    t_max[a] += r.delta[a];
  }
}

}  // namespace

OpaqueBricks::OpaqueBricks(const DenseGrid<float>& log_odds, float opaque_above)
    : fine_(log_odds.spec()), inv_cell_(1.0 / fine_.cell_size), opaque_above_(opaque_above) {
  const GridSpec& s = log_odds.spec();
  coarse_.origin = s.origin;
  coarse_.cell_size = s.cell_size * kBrick;
  coarse_.dims =
      CellIndex(bricks_along(s.dims.x()), bricks_along(s.dims.y()), bricks_along(s.dims.z()));
  masks_.assign(coarse_.cell_count(), Mask{});
  any_.assign(coarse_.cell_count(), 0);
  const int rows = coarse_.dims.y() * coarse_.dims.z();
  tbb::parallel_for(0, rows, [&](int row) {
    const int bj = row % coarse_.dims.y(), bk = row / coarse_.dims.y();
    for (int bi = 0; bi < coarse_.dims.x(); ++bi) {
      const std::size_t n = coarse_.linear(CellIndex(bi, bj, bk));
      masks_[n] = brick_mask(log_odds, opaque_above, bi, bj, bk);
      for (std::uint64_t w : masks_[n]) any_[n] |= w != 0;
    }
  });
}

std::int64_t OpaqueBricks::first_opaque(const Vec3& origin, const Vec3& dir, double near_m,
                                        double max_range_m, double* t_enter) const {
  const CellRay r(fine_, origin, dir, inv_cell_);
  double t, t_end;
  if (!r.clip(fine_.dims, max_range_m, t, t_end)) return -1;
  CellIndex cell;  // the walk's current cell, walk_segment's start rule
  for (int a = 0; a < 3; ++a) cell[a] = std::clamp(r.cell_at(a, t + 1e-9), 0, fine_.dims[a] - 1);
  CellIndex brick = cell / kBrick;
  double tb_max[3];
  for (int a = 0; a < 3; ++a) tb_max[a] = r.next_face_t(a, brick[a], kBrick);
  int entry_axis = -1;  // axis through which the walk entered the current brick
  while (true) {
    const int ab = argmin3(tb_max);
    const double tb_exit = std::min(tb_max[ab], t_end);
    if (any_[coarse_.linear(brick)] && tb_exit >= near_m) {
      if (entry_axis >= 0) cell = entry_cell(r, brick, entry_axis, t);
      const std::int64_t hit = walk_brick(r, masks_[coarse_.linear(brick)], brick, cell, t, t_end,
                                          near_m, fine_, t_enter);
      if (hit >= 0) return hit;
    }
    t = tb_max[ab];
    if (!(t < t_end)) return -1;
    brick[ab] += r.step[ab];
    if (brick[ab] < 0 || brick[ab] >= coarse_.dims[ab]) return -1;
    tb_max[ab] += kBrick * r.delta[ab];
    entry_axis = ab;
  }
}

}  // namespace evg::mapper

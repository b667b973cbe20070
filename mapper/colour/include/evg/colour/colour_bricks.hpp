#pragma once
// First opaque cell along a ray, fast: the grid is summarised in bricks of 8 x 8 x 8 cells, each
// a 512-bit mask of its opaque cells (one cache line, 4 MiB for 512 x 512 x 128 cells, where
// the float grid is 128 MiB and every cell step would miss the cache). The ray jumps over
// empty bricks and walks cell by cell (Amanatides-Woo) inside the others: the same cells in the
// same order as a plain walk_segment over the whole ray, minus the empty bricks.
#include <array>
#include <cstdint>
#include <vector>

#include "evg/core/grid.hpp"

namespace evg::mapper {

class OpaqueBricks {
 public:
  static constexpr int kBrick = 8;                 ///< cells per brick edge
  using Mask = std::array<std::uint64_t, kBrick>;  ///< word: z layer; bit: x + 8 y

  /// Summarises the cells with log-odds above `opaque_above` (TBB over brick rows). Keeps no
  /// reference to the grid.
  OpaqueBricks(const DenseGrid<float>& log_odds, float opaque_above);

  /// Linear index of the first opaque cell the ray origin + t dir (unit dir) meets with
  /// t_exit in [near_m, max_range_m], or -1; its entry distance in *t_enter if given.
  [[nodiscard]] std::int64_t first_opaque(const Vec3& origin, const Vec3& dir, double near_m,
                                          double max_range_m, double* t_enter = nullptr) const;

  [[nodiscard]] const GridSpec& coarse_spec() const { return coarse_; }
  [[nodiscard]] bool brick_has_opaque(const CellIndex& brick) const {
    return any_[coarse_.linear(brick)] != 0;
  }
  [[nodiscard]] float opaque_above() const { return opaque_above_; }

 private:
  GridSpec fine_;
  double inv_cell_;
  float opaque_above_;
  GridSpec coarse_;                ///< one cell per brick, same origin (may overhang the grid)
  std::vector<Mask> masks_;        ///< per brick, coarse_ linear order
  std::vector<std::uint8_t> any_;  ///< per brick: 1 if it holds an opaque cell
};

}  // namespace evg::mapper

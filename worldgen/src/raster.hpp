#pragma once
// The floor plan rasterised on the lattice: which cells are open floor, which are wall, and
// the wall and ceiling pieces as few rectangles as a greedy cover finds.
#include <cstdint>
#include <vector>

#include "layout.hpp"

namespace evg::worldgen::detail {

class Raster {
 public:
  /// Rasterises the zones with a margin of free lattice cells around them.
  explicit Raster(const Layout& layout);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  /// Lattice cell of the raster's (0, 0) cell.
  [[nodiscard]] Eigen::Vector2i offset() const { return offset_; }

  /// Zone owning lattice cell (x, y) (the first listed that covers it), -1 if none.
  [[nodiscard]] int zone_at(int x, int y) const;
  [[nodiscard]] bool open(int x, int y) const { return zone_at(x, y) >= 0; }
  /// A closed cell within a wall's thickness of an open one.
  [[nodiscard]] bool wall(int x, int y) const;

  /// Rectangles (lattice cells) covering every cell for which `pick(x, y)` holds, each only
  /// over cells of one `label(x, y)`; greedy: rows first, then as far down as they stay whole.
  template <class Pick, class Label>
  [[nodiscard]] std::vector<std::pair<Rect, int>> cover(Pick pick, Label label) const;

 private:
  int width_ = 0, height_ = 0;
  Eigen::Vector2i offset_{0, 0};
  std::vector<int> zone_;  ///< per raster cell
};

template <class Pick, class Label>
std::vector<std::pair<Rect, int>> Raster::cover(Pick pick, Label label) const {
  const int x_lo = offset_.x(), y_lo = offset_.y();
  std::vector<std::uint8_t> used(std::size_t(width_) * height_, 0);
  const auto taken = [&](int x, int y) -> std::uint8_t& {
    return used[std::size_t(y - y_lo) * width_ + (x - x_lo)];
  };
  std::vector<std::pair<Rect, int>> out;
  for (int y = y_lo; y < y_lo + height_; ++y)
    for (int x = x_lo; x < x_lo + width_; ++x) {
      if (taken(x, y) || !pick(x, y)) continue;
      const int l = label(x, y);
      int x1 = x + 1;
      while (x1 < x_lo + width_ && !taken(x1, y) && pick(x1, y) && label(x1, y) == l) ++x1;
      int y1 = y + 1;
      for (; y1 < y_lo + height_; ++y1) {
        bool whole = true;
        for (int xx = x; xx < x1 && whole; ++xx)
          whole = !taken(xx, y1) && pick(xx, y1) && label(xx, y1) == l;
        if (!whole) break;
      }
      for (int yy = y; yy < y1; ++yy)
        for (int xx = x; xx < x1; ++xx) taken(xx, yy) = 1;
      out.push_back({Rect{x, y, x1, y1}, l});
    }
  return out;
}

}  // namespace evg::worldgen::detail

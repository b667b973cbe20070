#include "raster.hpp"

#include <algorithm>
#include <climits>

namespace evg::worldgen::detail {

Raster::Raster(const Layout& layout) {
  Rect box{INT_MAX, INT_MAX, INT_MIN, INT_MIN};
  for (const Zone& z : layout.zones) {
    box.x0 = std::min(box.x0, z.rect.x0);
    box.y0 = std::min(box.y0, z.rect.y0);
    box.x1 = std::max(box.x1, z.rect.x1);
    box.y1 = std::max(box.y1, z.rect.y1);
  }
  box = box.grown(kWallUnits + 1);
  offset_ = Eigen::Vector2i(box.x0, box.y0);
  width_ = box.x1 - box.x0;
  height_ = box.y1 - box.y0;
  zone_.assign(std::size_t(width_) * height_, -1);
  // Later zones never take a cell from an earlier one: a corner belongs to the leg before it.
  for (int i = int(layout.zones.size()) - 1; i >= 0; --i) {
    const Rect& r = layout.zones[std::size_t(i)].rect;
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x)
        zone_[std::size_t(y - offset_.y()) * width_ + (x - offset_.x())] = i;
  }
}

int Raster::zone_at(int x, int y) const {
  const int rx = x - offset_.x(), ry = y - offset_.y();
  if (rx < 0 || ry < 0 || rx >= width_ || ry >= height_) return -1;
  return zone_[std::size_t(ry) * width_ + rx];
}

bool Raster::wall(int x, int y) const {
  if (open(x, y)) return false;
  for (int dy = -kWallUnits; dy <= kWallUnits; ++dy)
    for (int dx = -kWallUnits; dx <= kWallUnits; ++dx)
      if (open(x + dx, y + dy)) return true;
  return false;
}

}  // namespace evg::worldgen::detail

#include "evg/sim/contact_sheet.hpp"

#include <algorithm>
#include <cmath>

#include "evg/core/error.hpp"

namespace evg::sim {
namespace {

constexpr std::uint8_t kBackground = 24;
constexpr std::uint8_t kEmptyTile = 96;
constexpr int kGap = 4;           // between tiles [px]
constexpr int kTitleHeight = 24;  // title band [px]

/// Mean of a factor x factor block, per channel, grey expanded to RGB.
Rgb8 block_mean(const ImageU8& image, int x0, int y0, int factor) {
  unsigned sum[3] = {0, 0, 0};
  int count = 0;
  for (int y = y0; y < std::min(y0 + factor, image.height); ++y)
    for (int x = x0; x < std::min(x0 + factor, image.width); ++x, ++count)
      for (int c = 0; c < 3; ++c) sum[c] += image.at(x, y, image.channels == 3 ? c : 0);
  Rgb8 out{};
  for (int c = 0; c < 3; ++c) out[std::size_t(c)] = std::uint8_t((sum[c] + count / 2) / count);
  return out;
}

void fill_rect(ImageU8& rgb, int x0, int y0, int w, int h, std::uint8_t value) {
  for (int y = std::max(0, y0); y < std::min(rgb.height, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(rgb.width, x0 + w); ++x)
      for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = value;
}

void blit(ImageU8& dst, const ImageU8& src, int x0, int y0) {
  for (int y = 0; y < src.height && y0 + y < dst.height; ++y)
    std::copy(src.row(y), src.row(y) + std::size_t(std::min(src.width, dst.width - x0)) * 3,
              dst.row(y0 + y) + std::size_t(x0) * 3);
}

}  // namespace

ImageU8 fit_tile(const ImageU8& image, int w, int h) {
  ImageU8 tile(w, h, 3, image.empty() ? kEmptyTile : kBackground);
  if (image.empty()) return tile;
  if (image.channels != 1 && image.channels != 3)
    throw ShapeError("fit_tile: images need 1 or 3 channels, got " +
                     std::to_string(image.channels));
  const int factor = std::max({1, (image.width + w - 1) / w, (image.height + h - 1) / h});
  const int tw = (image.width + factor - 1) / factor, th = (image.height + factor - 1) / factor;
  const int ox = (w - tw) / 2, oy = (h - th) / 2;
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x) {
      const Rgb8 m = block_mean(image, x * factor, y * factor, factor);
      for (int c = 0; c < 3; ++c) tile.at(ox + x, oy + y, c) = m[std::size_t(c)];
    }
  return tile;
}

ImageU8 depth_picture(const ImageF& depth, double max_depth_m) {
  ImageU8 out(depth.width, depth.height, 3);
  for (int y = 0; y < depth.height; ++y)
    for (int x = 0; x < depth.width; ++x) {
      const float d = depth.at(x, y);
      if (!(d > 0.0f)) {
        out.at(x, y, 2) = 64;  // miss
        continue;
      }
      const double t = std::clamp(1.0 - d / max_depth_m, 0.0, 1.0);
      const auto g = std::uint8_t(std::lround(40 + 215 * t));
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = g;
    }
  return out;
}

ImageU8 tile_sheet(const std::vector<ImageU8>& tiles, const std::vector<std::string>& labels,
                   int columns, const std::string& title) {
  if (tiles.empty() || columns < 1 || labels.size() != tiles.size())
    throw ShapeError("tile_sheet: needs tiles, a label per tile and columns >= 1");
  const int tw = tiles[0].width, th = tiles[0].height;
  for (const ImageU8& t : tiles)
    if (t.width != tw || t.height != th || t.channels != 3)
      throw ShapeError("tile_sheet: tiles must be equal RGB images (use fit_tile)");
  const int cols = std::min<int>(columns, int(tiles.size()));
  const int rows = (int(tiles.size()) + cols - 1) / cols;
  const int title_w = text_width(title, 2) + 2 * kGap;
  ImageU8 sheet(std::max(title_w, cols * (tw + kGap) + kGap), kTitleHeight + rows * (th + kGap), 3,
                kBackground);
  draw_text(sheet, kGap, 5, title, 2);
  for (std::size_t n = 0; n < tiles.size(); ++n) {
    const int x0 = kGap + int(n % cols) * (tw + kGap);
    const int y0 = kTitleHeight + int(n / cols) * (th + kGap);
    blit(sheet, tiles[n], x0, y0);
    if (labels[n].empty()) continue;
    fill_rect(sheet, x0, y0, std::min(tw, text_width(labels[n]) + 4), 11, 0);
    draw_text(sheet, x0 + 2, y0 + 2, labels[n], 1, {255, 230, 120});
  }
  return sheet;
}

}  // namespace evg::sim

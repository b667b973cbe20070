#include <gtest/gtest.h>

#include "evg/core/error.hpp"
#include "evg/sim/contact_sheet.hpp"

namespace evg::sim {
namespace {

int lit_pixels(const ImageU8& rgb, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += rgb.at(x, y, 0) == 255;
  return n;
}

TEST(ContactSheet, TextStaysInsideItsWidthAndDiffersByGlyph) {
  ImageU8 a(100, 20, 3), b(100, 20, 3);
  draw_text(a, 3, 4, "V012", 1);
  draw_text(b, 3, 4, "V013", 1);
  EXPECT_EQ(text_width("V012"), 23);
  EXPECT_GT(lit_pixels(a, 3, 4, 3 + 23, 11), 20);
  EXPECT_EQ(lit_pixels(a, 0, 0, 100, 20), lit_pixels(a, 3, 4, 26, 11));  // nothing outside
  EXPECT_NE(a.data, b.data);
  ImageU8 c(100, 20, 3);
  draw_text(c, 3, 4, "v012", 1);  // lower case is drawn as upper case
  EXPECT_EQ(a.data, c.data);
  draw_text(c, 95, 15, "WWW", 2);  // clipped, no crash
}

TEST(ContactSheet, FitTileAveragesBlocksAndCentres) {
  ImageU8 checker(8, 4, 1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) checker.at(x, y) = ((x + y) & 1) ? 200 : 100;
  const ImageU8 t = fit_tile(checker, 4, 4);  // factor 2: 4 x 2, centred vertically
  ASSERT_EQ(t.channels, 3);
  for (int x = 0; x < 4; ++x) {
    EXPECT_EQ(t.at(x, 1, 0), 150);
    EXPECT_EQ(t.at(x, 2, 2), 150);
    EXPECT_NE(t.at(x, 0, 0), 150);  // padding row
  }
  EXPECT_EQ(fit_tile(ImageU8{}, 4, 4).at(2, 2, 1), 96);  // missing image: grey tile
  EXPECT_THROW((void)fit_tile(ImageU8(2, 2, 2), 4, 4), ShapeError);
}

TEST(ContactSheet, DepthNearIsBrighterAndMissesAreBlue) {
  ImageF depth(3, 1, 1);
  depth.at(0, 0) = 0.5f;
  depth.at(1, 0) = 5.0f;
  depth.at(2, 0) = 0.0f;
  const ImageU8 p = depth_picture(depth, 10.0);
  EXPECT_GT(p.at(0, 0, 0), p.at(1, 0, 0));
  EXPECT_EQ(p.at(2, 0, 0), 0);
  EXPECT_EQ(p.at(2, 0, 2), 64);
}

TEST(ContactSheet, SheetLaysTilesInRows) {
  std::vector<ImageU8> tiles(5, ImageU8(10, 8, 3, 77));
  const ImageU8 s = tile_sheet(tiles, {"A", "B", "C", "D", "E"}, 2, "T");
  EXPECT_EQ(s.width, 4 + 2 * 14);
  EXPECT_EQ(s.height, 24 + 3 * 12);
  EXPECT_EQ(s.at(4 + 14 + 9, 24 + 12 * 2 + 7, 1), 24);  // right of the last tile: background
  EXPECT_EQ(s.at(4 + 9, 24 + 12 * 2 + 7, 1), 77);       // inside the last tile
  EXPECT_THROW((void)tile_sheet(tiles, {"A"}, 2, "T"), ShapeError);
}

}  // namespace
}  // namespace evg::sim

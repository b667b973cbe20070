#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "evg/core/error.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::io {
namespace {
GridSpec small_spec() {
  GridSpec s;
  s.dims = CellIndex(6, 5, 4);
  s.cell_size = 0.05;
  s.origin = Vec3(-1, 2, 0.25);
  return s;
}
}  // namespace

TEST(GridIo, FloatGridRoundTrips) {
  test::TempDir tmp;
  DenseGrid<float> g(small_spec());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = float(i) * 0.25f - 3.0f;
  write_grid(tmp.file("g.evg"), g);
  const auto back = read_grid_f32(tmp.file("g.evg"));
  EXPECT_EQ(back.spec(), g.spec());
  EXPECT_EQ(back.values(), g.values());
  EXPECT_EQ(read_grid_info(tmp.file("g.evg")).dtype, GridDType::kFloat32);
}

TEST(GridIo, ReadingTheWrongCellTypeFails) {
  test::TempDir tmp;
  write_grid(tmp.file("u.evg"), DenseGrid<std::uint8_t>(small_spec(), 3));
  EXPECT_EQ(read_grid_u8(tmp.file("u.evg"))[7], 3);
  EXPECT_THROW(read_grid_f32(tmp.file("u.evg")), IoError);
}

TEST(GridIo, TruncatedFileIsAClearError) {
  test::TempDir tmp;
  write_grid(tmp.file("g.evg"), DenseGrid<float>(small_spec(), 1.0f));
  std::filesystem::resize_file(tmp.file("g.evg"), 80 + 10);
  try {
    read_grid_f32(tmp.file("g.evg"));
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
    EXPECT_EQ(e.path(), tmp.file("g.evg"));
  }
  std::filesystem::resize_file(tmp.file("g.evg"), 20);
  EXPECT_THROW(read_grid_f32(tmp.file("g.evg")), IoError);
}

TEST(GridIo, GarbageIsRejected) {
  test::TempDir tmp;
  std::ofstream(tmp.file("x.evg")) << std::string(200, 'x');
  EXPECT_THROW(read_grid_info(tmp.file("x.evg")), IoError);
  EXPECT_THROW(read_grid_info(tmp.file("missing.evg")), IoError);
}

TEST(GridIo, ColoursRoundTripAndMustBeSorted) {
  test::TempDir tmp;
  SparseColours c;
  c.spec = small_spec();
  c.cells = {1, 5, 9};
  c.rgb = {{{1, 2, 3}}, {{4, 5, 6}}, {{7, 8, 9}}};
  c.variance = {0.5f, 0.25f, 0.0f};
  write_colours(tmp.file("c.evc"), c);
  const auto back = read_colours(tmp.file("c.evc"));
  EXPECT_EQ(back.cells, c.cells);
  EXPECT_EQ(back.rgb, c.rgb);
  EXPECT_EQ(back.variance, c.variance);
  c.cells = {5, 1, 9};
  EXPECT_THROW(write_colours(tmp.file("d.evc"), c), ShapeError);
  EXPECT_FALSE(std::filesystem::exists(tmp.file("d.evc")));
}

}  // namespace evg::io

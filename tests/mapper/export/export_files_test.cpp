#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <fstream>
#include <memory>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/export/export.hpp"
#include "evg/io/image_io.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::mapper {
namespace {

// 20 x 16 x 10 cells of 5 cm, origin on the cell lattice; a 3 x 2 x 4 occupied box, an empty
// slab in front of it, the rest unknown.
DenseGrid<float> box_grid() {
  GridSpec s;
  s.dims = CellIndex(20, 16, 10);
  s.cell_size = 0.05;
  s.origin = Vec3(-0.5, 0.25, 0.0);
  DenseGrid<float> g(s, 0.0f);
  for (int k = 0; k < 4; ++k)
    for (int j = 5; j < 7; ++j)
      for (int i = 10; i < 13; ++i) g.at(CellIndex(i, j, k)) = 2.0f + k;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 2; i < 6; ++i) g.at(CellIndex(i, j, k)) = -1.5f;
  g.at(CellIndex(0, 0, 0)) = 0.3f;  // unknown: between the thresholds
  return g;
}

std::size_t ply_vertex_count(const std::string& path, std::vector<char>* body) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) n = std::stoul(line.substr(15));
  if (body) body->assign(std::istreambuf_iterator<char>(in), {});
  return n;
}

TEST(ExportFiles, PlyHoldsTheOccupiedCellsWithCompanionColours) {
  test::TempDir tmp;
  const auto g = box_grid();
  io::SparseColours colours;
  colours.spec = g.spec();
  const std::uint32_t first = std::uint32_t(g.spec().linear(CellIndex(10, 5, 0)));
  colours.cells = {first};
  colours.rgb = {{{200, 10, 20}}};
  ExportOptions o;
  EXPECT_EQ(write_ply(tmp.file("a.ply"), g, &colours, o), 24u);
  std::vector<char> body;
  ASSERT_EQ(ply_vertex_count(tmp.file("a.ply"), &body), 24u);
  ASSERT_EQ(body.size(), 24u * 15u);
  float xyz[3];
  std::memcpy(xyz, body.data(), 12);  // the first occupied cell in memory order
  const Vec3 c = g.spec().centre(CellIndex(10, 5, 0));
  EXPECT_NEAR(xyz[0], c.x(), 1e-6);
  EXPECT_NEAR(xyz[1], c.y(), 1e-6);
  EXPECT_NEAR(xyz[2], c.z(), 1e-6);
  EXPECT_EQ(std::uint8_t(body[12]), 200);
  EXPECT_EQ(std::uint8_t(body[13]), 10);
  const auto h = height_colour(g.spec().centre(CellIndex(11, 5, 0)).z(), o);
  EXPECT_EQ(std::uint8_t(body[15 + 12]), h[0]);  // second point: no colour, height-coded
  EXPECT_EQ(std::uint8_t(body[15 + 14]), h[2]);
}

TEST(ExportFiles, PlyRejectsAColourCompanionOfAnotherGrid) {
  test::TempDir tmp;
  io::SparseColours colours;
  colours.spec.dims = CellIndex(4, 4, 4);
  EXPECT_THROW(write_ply(tmp.file("a.ply"), box_grid(), &colours, ExportOptions()), ShapeError);
  EXPECT_EQ(colour_companion_path("/d/map.evg"), "/d/map.colour.evc");
}

TEST(ExportFiles, OctomapReadsTheBtFileBack) {
  test::TempDir tmp;
  const auto g = box_grid();
  EXPECT_EQ(write_octomap_bt(tmp.file("m.bt"), g, ExportOptions()), 24u);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(tmp.file("m.bt")));
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.05);
  const Thresholds th;
  std::size_t occupied = 0, free = 0;
  for (std::size_t n = 0; n < g.size(); ++n) {
    const Vec3 p = g.spec().centre(g.spec().cell_of_linear(n));
    const octomap::OcTreeNode* node = tree.search(p.x(), p.y(), p.z());
    const CellClass c = th.classify(g[n]);
    if (c == CellClass::kUnknown) {
      EXPECT_EQ(node, nullptr) << n;
      continue;
    }
    ASSERT_NE(node, nullptr) << n;
    EXPECT_EQ(tree.isNodeOccupied(node), c == CellClass::kOccupied) << n;
    occupied += c == CellClass::kOccupied;
    free += c == CellClass::kEmpty;
  }
  EXPECT_EQ(occupied, 24u);
  EXPECT_EQ(free, 4u * 16u * 4u);
  std::size_t leaves_occupied = 0;  // the tree holds nothing more than the grid's occupied cells
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    if (tree.isNodeOccupied(*it))
      leaves_occupied += std::size_t(std::lround(std::pow(it.getSize() / 0.05, 3)));
  EXPECT_EQ(leaves_occupied, 24u);
}

TEST(ExportFiles, PlanViewColoursTopOfLargestClusterEmptyAndUnknown) {
  test::TempDir tmp;
  auto g = box_grid();
  g.at(CellIndex(11, 6, 8)) = 1.0f;   // a lamp over the box: the box is the larger cluster
  g.at(CellIndex(17, 12, 8)) = 1.0f;  // a lamp over unknown: the lamp is the only cluster
  ExportOptions o;
  const ImageU8 plan = plan_view_classes(g, o);
  ASSERT_EQ(plan.width, 20);
  ASSERT_EQ(plan.height, 16);
  auto rgb = [&](int i, int j) {  // column (i, j): +y is up in the picture
    return std::array<std::uint8_t, 3>{plan.at(i, 15 - j, 0), plan.at(i, 15 - j, 1),
                                       plan.at(i, 15 - j, 2)};
  };
  EXPECT_EQ(rgb(11, 6), height_colour(g.spec().centre(CellIndex(11, 6, 3)).z(), o));
  EXPECT_EQ(rgb(3, 9), kPlanEmpty);
  EXPECT_EQ(rgb(15, 12), kPlanUnknown);
  EXPECT_EQ(rgb(17, 12), height_colour(g.spec().centre(CellIndex(17, 12, 8)).z(), o));
  EXPECT_EQ(rgb(0, 0), kPlanUnknown);
  write_plan_png(tmp.file("plan.png"), g, o);
  const ImageU8 back = io::read_image_u8(tmp.file("plan.png"));
  EXPECT_EQ(back.data, plan.data);
}

}  // namespace
}  // namespace evg::mapper

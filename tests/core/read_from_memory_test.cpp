// The readers' stream entry points (`read_*_from`): the path readers open the file and call
// them, and the fuzzers drive them on bytes in memory, so a file's bytes in memory must read
// exactly as the file does, a bad one must be refused naming the name given, and a header's
// claim must still be checked against the bytes the stream holds.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "evg/core/error.hpp"
#include "evg/io/calibration_io.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/io/ranges_io.hpp"
#include "evg/io/read_limits.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::io {
namespace {

std::istringstream bytes_of(const std::string& path) {
  return std::istringstream(test::read_file(path), std::ios::in | std::ios::binary);
}

/// Expects `read()` to throw an evg::IoError or InputError whose message names `name` and
/// contains `words`.
template <class Read>
void expect_refused(const std::string& name, const std::string& words, Read read) {
  try {
    (void)read();
    ADD_FAILURE() << "read without an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

GridSpec small_spec() {
  GridSpec s;
  s.dims = CellIndex(5, 3, 2);
  s.cell_size = 0.1;
  s.origin = Vec3(0.5, -1, 0);
  return s;
}

TEST(ReadFromMemory, RemainingBytesCountsFromThePositionAndKeepsIt) {
  std::istringstream in(std::string(10, 'x'));
  in.seekg(3);
  EXPECT_EQ(remaining_bytes(in, "m"), 7u);
  EXPECT_EQ(in.tellg(), std::istream::pos_type(3));
  std::istringstream failed;
  failed.setstate(std::ios::failbit);
  expect_refused("m", "size", [&] { return remaining_bytes(failed, "m"); });
}

TEST(ReadFromMemory, GridsAndColoursReadTheSameFromMemoryAsFromTheFile) {
  test::TempDir dir;
  DenseGrid<float> g(small_spec());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = 0.5f * float(i) - 4.0f;
  write_grid(dir.file("g.evg"), g);
  auto in = bytes_of(dir.file("g.evg"));
  const DenseGrid<float> back = read_grid_f32_from(in, "memory.evg");
  EXPECT_EQ(back.spec(), g.spec());
  EXPECT_EQ(back.values(), read_grid_f32(dir.file("g.evg")).values());
  auto info_in = bytes_of(dir.file("g.evg"));
  EXPECT_EQ(read_grid_info_from(info_in, "memory.evg").dtype, GridDType::kFloat32);

  write_grid(dir.file("u.evg"), DenseGrid<std::uint8_t>(small_spec(), 7));
  auto u_in = bytes_of(dir.file("u.evg"));
  EXPECT_EQ(read_grid_u8_from(u_in, "memory.evg")[4], 7);

  SparseColours c;
  c.spec = small_spec();
  c.cells = {2, 9, 29};
  c.rgb = {{{1, 2, 3}}, {{40, 50, 60}}, {{255, 0, 128}}};
  write_colours(dir.file("c.evc"), c);
  auto c_in = bytes_of(dir.file("c.evc"));
  const SparseColours c_back = read_colours_from(c_in, "memory.evc");
  EXPECT_EQ(c_back.cells, c.cells);
  EXPECT_EQ(c_back.rgb, c.rgb);
}

TEST(ReadFromMemory, ATruncatedOrOverlongGridInMemoryIsRefusedNamingTheGivenName) {
  test::TempDir dir;
  write_grid(dir.file("g.evg"), DenseGrid<float>(small_spec(), 1.0f));
  const std::string bytes = test::read_file(dir.file("g.evg"));
  std::istringstream truncated(bytes.substr(0, bytes.size() - 4));
  expect_refused("memory.evg", "truncated",
                 [&] { return read_grid_f32_from(truncated, "memory.evg"); });
  std::istringstream overlong(bytes + "x");
  expect_refused("memory.evg", "trailing",
                 [&] { return read_grid_f32_from(overlong, "memory.evg"); });
  std::istringstream header_only(bytes.substr(0, 40));
  expect_refused("memory.evg", "header",
                 [&] { return read_grid_info_from(header_only, "memory.evg"); });
}

TEST(ReadFromMemory, RangesReadTheSameFromMemoryAndTrailingBytesAreRefused) {
  test::TempDir dir;
  RangesFile file;
  file.dataset = "q";
  file.cameras = {0, 1};
  ViewRanges view;
  view.view_id = "v000";
  RangedFeature f;
  f.camera = 1;
  f.pixel = Vec2(12, 34);
  f.origin_world = Vec3(1, 2, 0.5);
  f.direction_world = Vec3(1, 0, 0);
  f.ranges = {0.5f, 1.5f, 3.0f};
  f.costs = {10.0f, 2.0f, 7.0f};
  f.best = 1;
  view.features.push_back(f);
  file.views.push_back(view);
  write_ranges(dir.file("r.evr"), file);
  auto in = bytes_of(dir.file("r.evr"));
  const RangesFile back = read_ranges_from(in, "memory.evr");
  const RangesFile from_file = read_ranges(dir.file("r.evr"));
  EXPECT_EQ(back.dataset, "q");
  EXPECT_EQ(back.cameras, from_file.cameras);
  ASSERT_EQ(back.views.size(), 1u);
  ASSERT_EQ(back.views[0].features.size(), 1u);
  EXPECT_EQ(back.views[0].features[0].ranges, from_file.views[0].features[0].ranges);
  EXPECT_EQ(back.views[0].features[0].best, 1);
  std::istringstream overlong(test::read_file(dir.file("r.evr")) + "x");
  expect_refused("memory.evr", "trailing",
                 [&] { return read_ranges_from(overlong, "memory.evr"); });
}

TEST(ReadFromMemory, CalibrationAndDataSetReadTheSameFromMemoryNamingTheirFile) {
  test::TempDir dir;
  CalibrationFile c;
  c.dataset = "hallway";
  c.method = "self-calibration";
  c.rig = make_equilateral_rig({});
  c.rig.cameras[1].model.k1 = 0.0321;
  c.views = 4;
  write_calibration(dir.file("c.json"), c);
  auto c_in = bytes_of(dir.file("c.json"));
  const CalibrationFile c_back = read_calibration_from(c_in, "memory.json");
  EXPECT_EQ(c_back.views, 4);
  EXPECT_DOUBLE_EQ(c_back.rig.cameras[1].model.k1, 0.0321);
  std::istringstream not_json("{\"format\": ");
  expect_refused("memory.json", "not valid JSON",
                 [&] { return read_calibration_from(not_json, "memory.json"); });

  Dataset d;
  d.name = "t";
  d.seed = 9;
  d.rig = make_equilateral_rig({});
  ViewRecord v;
  v.id = "v000";
  v.textured = {"a.png", "b.png", "c.png"};
  d.views.push_back(v);
  write_dataset(dir.path(), d);
  auto d_in = bytes_of(dir.file("dataset.json"));
  const Dataset d_back = read_dataset_from(d_in, "some/data");
  EXPECT_EQ(d_back.root, "some/data");
  EXPECT_EQ(d_back.seed, 9u);
  ASSERT_EQ(d_back.views.size(), 1u);
  EXPECT_EQ(d_back.views[0].textured, v.textured);
  std::istringstream wrong_format("{\"format\": \"evgrid-truth\"}");
  expect_refused("some/data/dataset.json", "format",
                 [&] { return read_dataset_from(wrong_format, "some/data"); });
}

}  // namespace
}  // namespace evg::io

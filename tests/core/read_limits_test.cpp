// Readers validate before they allocate (issue 16): each count a header states is checked
// against the bytes the file holds and this machine's memory first, and values no writer makes
// (NaN cells, repeated view ids) are refused naming the file and the value.
#include "evg/io/read_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "evg/core/error.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/io/image_io.hpp"
#include "evg/io/ranges_io.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::io {
namespace {
namespace fs = std::filesystem;

using test::read_file;

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

template <class T>
void patch(std::string& bytes, std::size_t offset, T value) {
  std::memcpy(bytes.data() + offset, &value, sizeof value);
}

GridSpec tiny_spec() {
  GridSpec s;
  s.dims = CellIndex(4, 3, 2);
  s.cell_size = 0.1;
  return s;
}

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(GridReader, RefusesHeaderClaimingMoreCellsThanFileHolds) {
  test::TempDir tmp;
  write_grid(tmp.file("g.evg"), DenseGrid<float>(tiny_spec(), 0.0f));
  std::string header = read_file(tmp.file("g.evg")).substr(0, 80);  // 80 bytes, no payload
  const std::int32_t dims[3] = {2048, 1024, 1024};                  // 2^31 cells, 8.6 GB
  for (int a = 0; a < 3; ++a) patch(header, 16 + 4 * a, dims[a]);
  patch(header, 64, std::uint64_t(1) << 31);
  write_bytes(tmp.file("huge.evg"), header);
  const std::string what = what_of([&] { (void)read_grid_f32(tmp.file("huge.evg")); });
  EXPECT_NE(what.find("claims 2147483648 cells"), std::string::npos) << what;
  EXPECT_NE(what.find("huge.evg"), std::string::npos) << what;
}

TEST(GridReader, RefusesNanAndInfiniteCellsNamingTheCell) {
  test::TempDir tmp;
  for (const float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    DenseGrid<float> g(tiny_spec(), 0.5f);
    g.at(CellIndex(1, 2, 1)) = bad;
    write_grid(tmp.file("bad.evg"), g);
    try {
      (void)read_grid_f32(tmp.file("bad.evg"));
      ADD_FAILURE() << "accepted a cell of " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), tmp.file("bad.evg"));
      EXPECT_EQ(e.key(), "cell (1, 2, 1)");
      EXPECT_NE(std::string(e.what()).find(std::isnan(bad) ? "nan" : "inf"), std::string::npos)
          << e.what();
    }
  }
}

TEST(GridReader, RefusesColourFileClaimingMoreColoursThanItHolds) {
  test::TempDir tmp;
  SparseColours c;
  c.spec = tiny_spec();
  c.cells = {1, 5};
  c.rgb = {{1, 2, 3}, {4, 5, 6}};
  write_colours(tmp.file("c.evc"), c);
  std::string bytes = read_file(tmp.file("c.evc"));
  patch(bytes, 64, std::uint64_t(20));  // within the cell count, far past the file's end
  write_bytes(tmp.file("c.evc"), bytes);
  const std::string what = what_of([&] { (void)read_colours(tmp.file("c.evc")); });
  EXPECT_NE(what.find("claims 20 cells"), std::string::npos) << what;
}

RangesFile no_views() {
  RangesFile f;
  f.dataset = "ds";
  f.cameras = {0, 1};
  return f;
}

TEST(RangesReader, RefusesSmallFileClaimingHundredMillionViews) {
  test::TempDir tmp;
  write_ranges(tmp.file("r.evr"), no_views());
  std::string bytes = read_file(tmp.file("r.evr"));
  patch(bytes, bytes.size() - 4, std::uint32_t(100000000));  // the view count comes last
  write_bytes(tmp.file("r.evr"), bytes);
  const std::string what = what_of([&] { (void)read_ranges(tmp.file("r.evr")); });
  EXPECT_NE(what.find("claims 100000000 views"), std::string::npos) << what;
}

TEST(RangesReader, RefusesAViewIdThatAppearsTwice) {
  test::TempDir tmp;
  RangesFile f = no_views();
  f.views.resize(2);
  f.views[0].view_id = f.views[1].view_id = "v003";
  write_ranges(tmp.file("r.evr"), f);
  try {
    (void)read_ranges(tmp.file("r.evr"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), tmp.file("r.evr"));
    EXPECT_EQ(e.key(), "view v003");
  }
}

Dataset two_views() {
  Dataset d;
  d.name = "t";
  d.grid.dims = CellIndex(8, 8, 4);
  d.rig = make_equilateral_rig({});
  ViewRecord v;
  v.id = "v000";
  v.plain = {"a.png", "b.png", "c.png"};
  d.views = {v, v};
  return d;
}

TEST(DatasetReader, RefusesDuplicateViewIds) {
  test::TempDir tmp;
  write_dataset(tmp.path(), two_views());
  try {
    (void)read_dataset(tmp.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), tmp.file("dataset.json"));
    EXPECT_EQ(e.key(), "views[1].id");
    EXPECT_NE(std::string(e.what()).find("v000"), std::string::npos) << e.what();
  }
}

TEST(DatasetReader, RefusesJsonFileOverTheStatedLimitBeforeParsing) {
  test::TempDir tmp;
  std::ofstream(tmp.file("dataset.json")) << "{";
  fs::resize_file(tmp.file("dataset.json"), kMaxJsonFileBytes + 1);  // sparse: no disk used
  const std::string what = what_of([&] { (void)read_dataset(tmp.path()); });
  EXPECT_NE(what.find("a JSON file of evgrid may hold"), std::string::npos) << what;
}

TEST(MemoryLimit, RefusesWhatWouldNotFitNamingBothSizes) {
  try {
    check_fits_in_memory("ds/dataset.json", "grid", 8'600'000'000ull, 4'000'000'000ull);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "grid");
    EXPECT_NE(std::string(e.what()).find("8.6 GB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("4.0 GB"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(check_fits_in_memory("x", "grid", 1000, 4000));
  EXPECT_GT(physical_memory_bytes(), 0u);
}

TEST(ImageReader, SizeErrorNamesTheFileAndTheView) {
  test::TempDir tmp;
  write_png(tmp.file("cam0.png"), ImageU8(4, 3, 3));
  try {
    (void)read_camera_image(tmp.file("cam0.png"), "v007", "cam0", 640, 480);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), tmp.file("cam0.png"));
    EXPECT_EQ(e.key(), "view v007 camera cam0");
    EXPECT_NE(std::string(e.what()).find("4x3"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_camera_image(tmp.file("cam0.png"), "v007", "cam0", 4, 3).width, 4);
}

}  // namespace
}  // namespace evg::io

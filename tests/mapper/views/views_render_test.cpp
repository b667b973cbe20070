// Panoramas, plan views and runthroughs of small grids whose pictures are known in advance.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "evg/test/temp_dir.hpp"
#include "evg/views/panorama.hpp"
#include "evg/views/plan_view.hpp"
#include "panorama_reference.hpp"

namespace evg::mapper {
namespace {

const Rgb8 kRed{200, 10, 10}, kBlue{10, 10, 200}, kGreen{10, 200, 10}, kYellow{220, 220, 0};

GridSpec small_spec() {
  GridSpec s;
  s.dims = CellIndex(40, 40, 20);
  s.cell_size = 0.05;
  return s;
}

/// Opaque cells with optional colours, kept sorted for io::SparseColours.
struct Scene {
  DenseGrid<float> grid{small_spec(), -1.0f};
  std::map<std::uint32_t, Rgb8> painted;
  void set(int i, int j, int k, std::optional<Rgb8> rgb) {
    grid.at(CellIndex(i, j, k)) = 2.0f;
    if (rgb) painted[std::uint32_t(grid.spec().linear(CellIndex(i, j, k)))] = *rgb;
  }
  io::SparseColours colours() const {
    io::SparseColours c;
    c.spec = grid.spec();
    for (const auto& [cell, rgb] : painted) {
      c.cells.push_back(cell);
      c.rgb.push_back(rgb);
    }
    return c;
  }
};

Scene red_wall() {  // cells i = 30 (x from 1.5 m), the whole y-z extent
  Scene s;
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 40; ++j) s.set(30, j, k, kRed);
  return s;
}

Rgb8 pixel(const ImageU8& img, int x, int y) {
  return {img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)};
}

int column_of_azimuth(double azimuth_deg, const PanoramaOptions& o) {
  return int(std::floor((o.hfov_rad / 2 - azimuth_deg * kPi / 180) / o.hfov_rad * o.width));
}

TEST(Panorama, WallFillsExactlyItsAngularExtent) {
  const Scene s = red_wall();
  const io::SparseColours c = s.colours();
  const ColouredGrid g(s.grid, c);
  PanoramaOptions o;
  const ImageU8 img = render_panorama(g, {Vec3(0.5, 1.0, 0.5), 0.0}, o);
  ASSERT_EQ(img.width, 720);
  ASSERT_EQ(img.height, 300);
  const int mid = o.height / 2;
  EXPECT_EQ(pixel(img, o.width / 2, mid), kRed);
  // The wall's ends are 1 m to each side at 1 m ahead: azimuth +-45 degrees.
  EXPECT_EQ(pixel(img, column_of_azimuth(44.0, o), mid), kRed);
  EXPECT_EQ(pixel(img, column_of_azimuth(46.0, o), mid), o.background);
  EXPECT_EQ(pixel(img, column_of_azimuth(-44.0, o), mid), kRed);
  EXPECT_EQ(pixel(img, column_of_azimuth(-46.0, o), mid), o.background);
  // Straight ahead the wall spans z 0..1 m from 0.5 m: height +-0.5 on the unit cylinder.
  const double top = std::tan(o.vfov_rad / 2);
  const int row_inside = int((1.0 - 0.45 / top) / 2.0 * o.height);
  const int row_outside = int((1.0 - 0.55 / top) / 2.0 * o.height);
  EXPECT_EQ(pixel(img, o.width / 2, row_inside), kRed);
  EXPECT_EQ(pixel(img, o.width / 2, row_outside), o.background);
}

TEST(Panorama, FacingAwaySeesNothingAndUnpaintedCellsAreFlagged) {
  Scene s = red_wall();
  s.set(20, 20, 10, std::nullopt);  // opaque, never painted, straight ahead of the standpoint
  const io::SparseColours c = s.colours();
  const ColouredGrid g(s.grid, c);
  PanoramaOptions o;
  o.width = 181;
  o.height = 61;
  const ImageU8 ahead = render_panorama(g, {Vec3(0.5, 1.025, 0.525), 0.0}, o);
  EXPECT_EQ(pixel(ahead, 90, 30), o.uncoloured);
  const ImageU8 away = render_panorama(g, {Vec3(0.5, 1.025, 0.525), kPi}, o);
  for (int x = 0; x < o.width; x += 10) EXPECT_EQ(pixel(away, x, 30), o.background);
}

TEST(Panorama, BrickCastMatchesTheCellWalkReference) {
  Scene s = red_wall();
  for (int n = 0; n < 300; ++n) {  // scattered cells, some painted, some not
    const int i = (n * 7) % 29, j = (n * 13) % 40, k = (n * 5) % 20;
    s.set(i, j, k, n % 3 ? std::optional<Rgb8>(n % 2 ? kBlue : kGreen) : std::nullopt);
  }
  const io::SparseColours c = s.colours();
  const ColouredGrid g(s.grid, c);
  PanoramaOptions o;
  o.width = 240;
  o.height = 100;
  const Standpoint at{Vec3(0.3, 0.9, 0.45), 0.2};
  const ImageU8 fast = render_panorama(g, at, o);
  const ImageU8 ref = render_panorama_reference(g, at, o);
  int differ = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) differ += pixel(fast, x, y) != pixel(ref, x, y);
  EXPECT_LE(differ, 2);  // a ray through a brick corner may tie the other way
}

TEST(PlanView, ShowsTheTopOfTheLargestClusterOfEachColumn) {
  Scene s;
  for (int k = 0; k < 2; ++k) s.set(5, 5, k, kBlue);  // floor only
  for (int k = 0; k < 2; ++k) s.set(6, 5, k, kBlue);  // floor, and a thicker table top
  for (int k = 10; k < 15; ++k) s.set(6, 5, k, k == 14 ? std::optional(kGreen) : std::nullopt);
  for (int k = 10; k < 15; ++k)  // top cell never painted
    s.set(7, 5, k, k == 12 ? std::optional(kYellow) : std::nullopt);
  for (int k = 3; k < 5; ++k) s.set(8, 5, k, std::nullopt);  // nothing painted at all
  const io::SparseColours c = s.colours();
  const ColouredGrid g(s.grid, c);
  EXPECT_EQ(largest_cluster(s.grid, 6, 5, g.opaque_above()).bottom, 10);
  EXPECT_EQ(largest_cluster(s.grid, 6, 5, g.opaque_above()).top, 14);
  const PlanViewOptions o;
  const ImageU8 img = render_plan_view(g, o);
  ASSERT_EQ(img.width, 40);
  ASSERT_EQ(img.height, 40);
  const int row = 40 - 1 - 5;  // +y is up
  EXPECT_EQ(pixel(img, 5, row), kBlue);
  EXPECT_EQ(pixel(img, 6, row), kGreen);
  EXPECT_EQ(pixel(img, 7, row), kYellow);
  EXPECT_EQ(pixel(img, 8, row), o.uncoloured);
  EXPECT_EQ(pixel(img, 9, row), o.background);
  EXPECT_EQ(pixel(img, 5, 5), o.background);  // column j = 34, empty
}

TEST(PlanView, EqualClustersGoToTheHigherOne) {
  Scene s;
  for (int k : {0, 1, 2, 8, 9, 10}) s.set(3, 3, k, std::nullopt);
  const ColouredGrid g(s.grid, s.colours());
  EXPECT_EQ(largest_cluster(s.grid, 3, 3, g.opaque_above()).bottom, 8);
  EXPECT_EQ(largest_cluster(s.grid, 3, 4, g.opaque_above()).top, -1);
}

TEST(Views, ColoursOfAnotherGridAreRejected) {
  const Scene s = red_wall();
  io::SparseColours c = s.colours();
  c.spec.cell_size = 0.1;
  EXPECT_THROW(ColouredGrid(s.grid, c), ShapeError);
}

TEST(Standpoints, ParseAndRejectWithTheKey) {
  const Standpoint p = parse_standpoint("1.5,2,0.5,90", "--panorama");
  EXPECT_EQ(p.p_world, Vec3(1.5, 2, 0.5));
  EXPECT_NEAR(p.yaw_rad, kPi / 2, 1e-12);
  for (const char* bad : {"1,2,3", "1,2,3,x", "1,2,3,4,5", "1,2,nan,0"}) {
    try {
      (void)parse_standpoint(bad, "--panorama");
      FAIL() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "--panorama");
    }
  }
}

TEST(Standpoints, FollowTheTraverseAtTheRequestedHeight) {
  io::Dataset ds;
  ds.floor_z = 0.1;
  for (int stop = 0; stop < 3; ++stop) {
    for (double heading : {0.0, kPi / 2}) {
      io::ViewRecord v;
      v.stop = stop;
      v.T_world_rig = make_pose(Vec3(1.0 + 0.4 * stop, 2.0, 0.6), heading);
      ds.views.push_back(v);
    }
  }
  io::ViewRecord overhead;
  overhead.kind = io::ViewKind::kOverhead;
  overhead.T_world_rig = make_pose(Vec3(9, 9, 9), 0);
  ds.views.push_back(overhead);
  const auto sp = traverse_standpoints(ds, 0.5, 1);
  ASSERT_EQ(sp.size(), 5u);
  EXPECT_NEAR(sp[1].p_world.x(), 1.2, 1e-12);
  for (const Standpoint& s : sp) {
    EXPECT_NEAR(s.p_world.z(), 0.6, 1e-12);
    EXPECT_NEAR(s.yaw_rad, 0.0, 1e-12);
  }
  EXPECT_THROW((void)traverse_standpoints(io::Dataset{}, 0.5), InputError);
}

TEST(Standpoints, RefusesBetweenBeyondTheFrameLimitNamingTheCount) {
  io::Dataset ds;  // 25 stops, as the default hallway
  for (int stop = 0; stop < 25; ++stop) {
    io::ViewRecord v;
    v.stop = stop;
    v.T_world_rig = make_pose(Vec3(0.4 * stop, 0, 0.6), 0);
    ds.views.push_back(v);
  }
  try {
    (void)traverse_standpoints(ds, 0.5, 1000000);  // issue 16: 34 h of rendering accepted
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "between");
    EXPECT_NE(std::string(e.what()).find("24000025 frames"), std::string::npos) << e.what();
  }
  const int most = int(kMaxRunthroughFrames - 1) / 24 - 1;  // the largest the message offers
  EXPECT_LE(traverse_standpoints(ds, 0.5, most).size(), kMaxRunthroughFrames);
  EXPECT_THROW((void)traverse_standpoints(ds, 0.5, most + 1), InputError);
}

TEST(Runthrough, WritesFramesAndAnAnimatedGif) {
  const Scene s = red_wall();
  const io::SparseColours c = s.colours();
  const ColouredGrid g(s.grid, c);
  PanoramaOptions o;
  o.width = 90;
  o.height = 40;
  test::TempDir tmp;
  const std::string dir = tmp.file("run");
  const std::vector<Standpoint> sp = {{Vec3(0.5, 1.0, 0.5), 0.0}, {Vec3(0.7, 1.0, 0.5), 0.3}};
  const RunthroughResult r = write_runthrough(g, sp, o, dir, 2.0);
  ASSERT_EQ(r.frames.size(), 2u);
  for (const std::string& f : r.frames) EXPECT_EQ(io::read_image_u8(f).width, 90);
  const ImageU8 first = io::read_image_u8(r.gif);
  EXPECT_EQ(first.width, 90);
  EXPECT_EQ(first.height, 40);
  EXPECT_FALSE(std::filesystem::exists(dir + ".partial"));
  EXPECT_THROW(write_runthrough(g, {}, o, dir), InputError);
}

}  // namespace
}  // namespace evg::mapper

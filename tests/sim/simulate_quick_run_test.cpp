// End to end on the quick hallway: layout, readers, counts, determinism, atomic output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "evg/core/error.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/io/image_io.hpp"
#include "evg/io/pose_noise_spec.hpp"
#include "evg/sim/pose_noise.hpp"
#include "evg/sim/simulate.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::sim {
namespace {
namespace fs = std::filesystem;

const Scene& quick_hallway() {
  static const Scene scene = [] {
    Scene s = load_scene(std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene");
    make_quick(s);
    return s;
  }();
  return scene;
}

/// Relative path -> contents of every file under `dir`.
std::map<std::string, std::string> read_tree(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    files[fs::relative(e.path(), dir).string()] = s.str();
  }
  return files;
}

TEST(SimulateQuickRun, WritesACompleteReadableDataSet) {
  test::TempDir tmp;
  const std::string out = tmp.file("ds");
  const Scene& scene = quick_hallway();
  std::size_t last_done = 0, reports = 0;
  const SimulateResult r =
      simulate(scene, {}, out, [&](const std::string& stage, std::size_t done, std::size_t) {
        if (stage == "render") last_done = done, ++reports;
      });
  const std::size_t ground = std::size_t(scene.traverse.stops) * scene.traverse.headings;
  const std::size_t overhead = scene.overhead.size();
  EXPECT_EQ(r.views, ground + overhead);
  EXPECT_EQ(r.images, ground * 6 + overhead * 3);  // the 606-image layout, scaled down
  EXPECT_EQ(last_done, r.images);
  EXPECT_GT(reports, 0u);
  EXPECT_FALSE(fs::exists(out + ".partial"));

  const io::Dataset d = io::read_dataset(out);
  const io::DatasetTruth t = io::read_truth(out);
  ASSERT_EQ(d.views.size(), r.views);
  ASSERT_EQ(t.views.size(), r.views);
  EXPECT_EQ(d.grid, scene.grid);
  EXPECT_EQ(d.views.back().kind, io::ViewKind::kOverhead);
  EXPECT_TRUE(d.views.back().textured.empty());
  std::size_t listed = 0;
  for (std::size_t v = 0; v < d.views.size(); ++v) {
    EXPECT_EQ(d.views[v].id, t.views[v].id);
    EXPECT_TRUE(d.views[v].T_world_rig.isApprox(t.views[v].T_world_rig, 1e-12));  // no noise
    for (const auto* list :
         {&d.views[v].textured, &d.views[v].plain, &t.views[v].depth, &t.views[v].material})
      for (const std::string& rel : *list) {
        EXPECT_TRUE(fs::is_regular_file(d.path(rel))) << rel;
        ++listed;
      }
    EXPECT_TRUE(fs::exists(out + "/pictures/" + d.views[v].id + ".png"));
  }
  EXPECT_EQ(listed, r.images + 2 * r.views * 3);
  EXPECT_TRUE(fs::exists(out + "/pictures/run.png"));
  const ImageU8 plain = io::read_image_u8(d.path(d.views[0].plain[0]));
  EXPECT_EQ(plain.width, d.rig.cameras[0].model.width);
  const ImageF depth = io::read_image_f32(d.path(t.views[0].depth[0]));
  EXPECT_EQ(depth.height, plain.height);

  // The truth: occupancy on the data set's grid, both flags present; a calibration error.
  const auto flags = io::read_grid_u8(d.path(t.occupancy));
  EXPECT_EQ(flags.spec(), d.grid);
  EXPECT_GT(r.occupied_cells, 0u);
  EXPECT_GT(r.observed_cells, r.occupied_cells / 10);
  EXPECT_LE(t.calibration_residual_px, scene.imperfections.calibration_residual_px + 1e-9);
  EXPECT_GT(t.calibration_residual_px, 0.0);
  EXPECT_NE(d.rig.cameras[1].model.cx, t.rig.cameras[1].model.cx);
  EXPECT_FALSE(io::read_colours(d.path(t.albedo)).cells.empty());
}

TEST(SimulateQuickRun, SameSeedGivesIdenticalBytesOtherSeedDoesNot) {
  test::TempDir tmp;
  SimulateOptions o;
  o.seed = 5;
  o.pose_noise = io::parse_pose_noise("jitter=0.01m,0.5deg,drift=0.002m,0.1deg");
  (void)simulate(quick_hallway(), o, tmp.file("a"), {});
  o.threads = 1;  // a different thread count must not change a byte
  (void)simulate(quick_hallway(), o, tmp.file("b"), {});
  o.threads = 0;
  o.seed = 6;
  (void)simulate(quick_hallway(), o, tmp.file("c"), {});
  const auto a = read_tree(tmp.file("a")), b = read_tree(tmp.file("b")),
             c = read_tree(tmp.file("c"));
  ASSERT_EQ(a.size(), b.size());
  std::size_t differing = 0;
  for (const auto& [name, bytes] : a)
    if (b.at(name) != bytes && ++differing <= 5) ADD_FAILURE() << name << " differs";
  EXPECT_EQ(differing, 0u);
  EXPECT_TRUE(a.at("images/v000/cam0_plain.png") != c.at("images/v000/cam0_plain.png"));
  EXPECT_TRUE(a.at("dataset.json") != c.at("dataset.json"));
  // The world is the same whatever the seed: so are the occupied cells.
  const auto occupied = [&](const std::string& run) {
    const auto flags = io::read_grid_u8(tmp.file(run + "/truth/occupancy.evg"));
    std::vector<bool> bits;
    for (std::uint8_t f : flags.values()) bits.push_back(f & kTruthOccupied);
    return bits;
  };
  EXPECT_TRUE(occupied("a") == occupied("c"));
}

TEST(SimulateQuickRun, PoseNoiseMovesOnlyTheReportedPoses) {
  test::TempDir tmp;
  SimulateOptions o;
  o.pose_noise = io::parse_pose_noise("jitter=0.02m,1deg");
  o.pictures = false;
  (void)simulate(quick_hallway(), o, tmp.file("ds"), {});
  const io::Dataset d = io::read_dataset(tmp.file("ds"));
  const io::DatasetTruth t = io::read_truth(tmp.file("ds"));
  EXPECT_DOUBLE_EQ(t.pose_noise.jitter_m, 0.02);
  EXPECT_FALSE(fs::exists(tmp.file("ds/pictures")));
  for (std::size_t v = 0; v < d.views.size(); ++v) {
    const bool moved = !d.views[v].T_world_rig.isApprox(t.views[v].T_world_rig, 1e-9);
    EXPECT_EQ(moved, d.views[v].kind == io::ViewKind::kGround) << d.views[v].id;
  }
}

TEST(SimulateQuickRun, NoImperfectionsReportsTheTrueCalibration) {
  test::TempDir tmp;
  SimulateOptions o;
  o.imperfections = false;
  o.pictures = false;
  (void)simulate(quick_hallway(), o, tmp.file("ds"), {});
  const io::Dataset d = io::read_dataset(tmp.file("ds"));
  const io::DatasetTruth t = io::read_truth(tmp.file("ds"));
  EXPECT_EQ(t.calibration_residual_px, 0.0);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(d.rig.cameras[c].model.k1, 0.0);
    EXPECT_EQ(t.rig.cameras[c].model.cx, d.rig.cameras[c].model.cx);
    EXPECT_EQ(t.cameras[c].noise_sigma, 0.0);
  }
}

TEST(SimulateQuickRun, BadOptionsLeaveTheOldOutputAlone) {
  test::TempDir tmp;
  const std::string out = tmp.file("ds");
  fs::create_directories(out);
  std::ofstream(out + "/keep") << "old";
  SimulateOptions o;
  o.threads = -1;
  EXPECT_THROW((void)simulate(quick_hallway(), o, out, {}), InputError);
  Scene broken = quick_hallway();
  broken.traverse.stops = 0;
  EXPECT_THROW((void)simulate(broken, {}, out, {}), InputError);
  EXPECT_TRUE(fs::exists(out + "/keep"));
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

TEST(SimulateQuickRun, UnwritableOutputIsAnIoErrorNamingThePath) {
  test::TempDir tmp;
  std::ofstream(tmp.file("file")) << "x";
  try {
    (void)simulate(quick_hallway(), {}, tmp.file("file/ds"), {});
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(e.path().find("file/ds"), std::string::npos);
  }
}

}  // namespace
}  // namespace evg::sim

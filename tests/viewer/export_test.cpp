// Finding a run's files and writing the page's data: scene.json, cells.bin, the images.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "evg/core/error.hpp"
#include "evg/core/rig.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/image_io.hpp"
#include "evg/test/temp_dir.hpp"
#include "evg/viewer/viewer.hpp"

namespace fs = std::filesystem;

namespace evg::viewer {
namespace {

GridSpec spec() {
  GridSpec s;
  s.dims = CellIndex(6, 5, 4);
  s.cell_size = 0.5;
  s.origin = Vec3(0, 0, -0.5);
  return s;
}

void write_text(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

/// RUN/map.evg (3 occupied cells, 2 coloured), RUN/dataset with truth (one missed cell), two
/// stops of two views each plus an overhead view, RUN/scores.json; a fake bundled page.
struct SmallRun {
  evg::test::TempDir tmp;
  std::string run = tmp.file("run"), web = tmp.file("web");
  SmallRun() {
    const std::string ds = run + "/dataset";
    fs::create_directories(ds + "/truth");
    io::Dataset d;
    d.name = "viewer-test";
    d.grid = spec();
    d.floor_z = 0.0;
    d.rig = make_equilateral_rig({});
    for (int stop = 0; stop < 2; ++stop)
      for (int h = 0; h < 2; ++h) {
        io::ViewRecord v;
        v.id = "v00" + std::to_string(2 * stop + h);
        v.stop = stop;
        v.heading_rad = h * kPi / 2;
        v.T_world_rig = make_pose(Vec3(1.0 + stop, 1.0, 0.5), v.heading_rad);
        for (int cam = 0; cam < 3; ++cam)
          v.plain.push_back("images/" + v.id + "/cam" + std::to_string(cam) + "_plain.png");
        d.views.push_back(v);
      }
    io::ViewRecord over;
    over.id = "v100";
    over.kind = io::ViewKind::kOverhead;
    over.T_world_rig = make_pose(Vec3(1, 1, 3), 0);
    // Paths that leave the data set, and one that stays.
    over.plain = {"../outside.png", "/etc/passwd", "images/v100/cam2_plain.png"};
    d.views.push_back(over);
    io::write_dataset(ds, d);
    ImageU8 image(4, 3, 3);
    for (int i = 0; i < 4; ++i)
      for (const auto& rel : d.views[i].plain) {
        fs::create_directories(fs::path(ds + "/" + rel).parent_path());
        io::write_png(ds + "/" + rel, image);
      }
    DenseGrid<std::uint8_t> truth(spec(), kTruthObserved);
    DenseGrid<float> grid(spec(), -1.0f);
    for (std::size_t n : {3, 30, 60}) {
      grid[n] = 2.0f;
      truth[n] |= kTruthOccupied;
    }
    truth[40] |= kTruthOccupied;  // missed: the grid says unknown
    grid[40] = 0.0f;
    io::DatasetTruth t;
    t.rig = d.rig;
    t.cameras.resize(d.rig.size());
    t.occupancy = "truth/occupancy.evg";
    io::write_grid(ds + "/" + t.occupancy, truth);
    io::write_truth(ds, t);
    io::write_grid(run + "/map.evg", grid);
    io::SparseColours c;
    c.spec = spec();
    c.cells = {3, 60};
    c.rgb = {{{1, 2, 3}}, {{4, 5, 6}}};
    io::write_colours(run + "/map.colour.evc", c);
    write_text(run + "/scores.json", R"({"bands": {"all": {"occupied_f1": 0.5}}})");
    write_text(web + "/index.html", "<!doctype html>");
    write_text(web + "/viewer.js", "// page");
  }
};

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(ViewerRunFiles, FindsGridColoursDatasetTruthAndScores) {
  SmallRun r;
  const RunFiles f = find_run_files(r.run);
  EXPECT_EQ(f.grid_path, r.run + "/map.evg");
  EXPECT_EQ(f.colours_path, r.run + "/map.colour.evc");
  EXPECT_EQ(f.dataset_dir, r.run + "/dataset");
  EXPECT_EQ(f.truth_path, r.run + "/dataset/truth/occupancy.evg");
  EXPECT_EQ(f.scores_path, r.run + "/scores.json");
}

TEST(ViewerRunFiles, TakesTheOneGridOfAnotherNameAndADataSetFolderAsTheRun) {
  SmallRun r;
  fs::rename(r.run + "/map.evg", r.run + "/other.evg");
  EXPECT_EQ(find_run_files(r.run).grid_path, r.run + "/other.evg");
  io::write_grid(r.run + "/second.evg", DenseGrid<float>(spec(), 0.0f));
  EXPECT_EQ(find_run_files(r.run).grid_path, "");  // two grids: it does not guess
  const RunFiles ds = find_run_files(r.run + "/dataset");
  EXPECT_EQ(ds.dataset_dir, r.run + "/dataset");
  EXPECT_EQ(ds.grid_path, "");
}

TEST(ViewerRunFiles, RefusesAFolderWithNothingToShowAndNoFolder) {
  evg::test::TempDir tmp;
  EXPECT_THROW((void)find_run_files(tmp.path()), InputError);
  EXPECT_THROW((void)find_run_files(tmp.file("missing")), InputError);
}

TEST(ViewerExport, WritesSceneCellsScoresImagesAndThePage) {
  SmallRun r;
  ExportOptions o;
  o.web_dir = r.web;
  const std::string out = r.tmp.file("out");
  const ExportSummary s = export_viewer(find_run_files(r.run), out, o);
  EXPECT_EQ(s.occupied, 3u);
  EXPECT_EQ(s.cells, 4u);
  EXPECT_EQ(s.stops, 2u);
  EXPECT_EQ(s.images.size(), 13u);  // 4 x 3 ground, 1 overhead
  ASSERT_EQ(s.notes.size(), 2u);    // the overhead images outside the data set
  EXPECT_NE(s.notes[0].find("../outside.png"), std::string::npos);
  EXPECT_NE(s.notes[1].find("/etc/passwd"), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/index.html"));
  EXPECT_TRUE(fs::exists(out + "/viewer.js"));
  EXPECT_TRUE(fs::exists(out + "/dataset/images/v003/cam2_plain.png"));
  EXPECT_FALSE(fs::exists(out + "/dataset/images/v100"));  // linked but not in the data set
  EXPECT_TRUE(fs::exists(out + "/data/scores.json"));
  EXPECT_EQ(fs::file_size(out + "/data/cells.bin"), 40u);
  const auto scene = read_json(out + "/data/scene.json");
  EXPECT_EQ(scene["format"], "evgrid-view");
  EXPECT_EQ(scene["cells"]["count"], 4);
  EXPECT_EQ(scene["cells"]["occupied"], 3);
  EXPECT_EQ(scene["cells"]["rgb_offset"], 24);
  EXPECT_EQ(scene["cells"]["flags_offset"], 36);
  EXPECT_EQ(scene["cells"]["per_verdict"]["missed"], 1);
  EXPECT_EQ(scene["cells"]["per_verdict"]["true occupied"], 3);
  EXPECT_TRUE(scene["cells"]["has_truth"].get<bool>());
  EXPECT_EQ(scene["grid"]["dims"], nlohmann::json::array({6, 5, 4}));
  ASSERT_EQ(scene["stops"].size(), 2u);
  EXPECT_EQ(scene["stops"][1]["views"].size(), 2u);
  EXPECT_DOUBLE_EQ(scene["stops"][1]["position"][0].get<double>(), 2.0);
  EXPECT_NEAR(scene["stops"][0]["views"][1]["yaw_rad"].get<double>(), kPi / 2, 1e-12);
  EXPECT_EQ(scene["stops"][0]["views"][0]["images"][0], "dataset/images/v000/cam0_plain.png");
  EXPECT_EQ(scene["overhead"][0]["images"],
            nlohmann::json::array({"dataset/images/v100/cam2_plain.png"}));
  EXPECT_EQ(scene["bands"].size(), 3u);
  EXPECT_EQ(scene["verdicts"][0]["name"], "false free");
  EXPECT_EQ(scene["verdicts"][0]["rgb"], nlohmann::json::array({230, 25, 25}));
}

TEST(ViewerExport, WithoutImagesOrTruthItSaysWhatIsMissing) {
  SmallRun r;
  fs::remove(r.run + "/dataset/truth/occupancy.evg");
  ExportOptions o;
  o.web_dir = r.web;
  o.copy_images = false;
  const std::string out = r.tmp.file("out");
  const ExportSummary s = export_viewer(find_run_files(r.run), out, o);
  EXPECT_EQ(s.cells, 3u);
  EXPECT_FALSE(fs::exists(out + "/dataset"));
  bool said = false;
  for (const auto& note : s.notes) said |= note.find("no truth") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_FALSE(read_json(out + "/data/scene.json")["cells"]["has_truth"].get<bool>());
}

TEST(ViewerExport, AnUnbuiltPageIsAnIoErrorAndLeavesNothing) {
  SmallRun r;
  ExportOptions o;
  o.web_dir = r.tmp.file("no-page");
  const std::string out = r.tmp.file("out");
  EXPECT_THROW((void)export_viewer(find_run_files(r.run), out, o), IoError);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

}  // namespace
}  // namespace evg::viewer

// Colour projection on an analytic scene: a wall of cells with a known colour per cell, seen by
// cameras whose images are rendered by intersecting each pixel ray with the wall plane.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "colour_detail.hpp"
#include "evg/colour/colour.hpp"
#include "evg/core/colour_gamma.hpp"
#include "evg/core/error.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/io/image_io.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::mapper {
namespace {

constexpr int kWallI = 30;  // the wall occupies cells i = 30, its front face at x = 1.5 m

GridSpec scene_spec() {
  GridSpec s;
  s.dims = CellIndex(40, 40, 20);
  s.cell_size = 0.05;
  return s;
}

std::array<std::uint8_t, 3> wall_colour(int j, int k) {
  return {std::uint8_t((j * 37 + k * 11) % 251), std::uint8_t((j * 13 + k * 71) % 241),
          std::uint8_t((j * 5 + k * 3) * 7 % 255)};
}

DenseGrid<float> wall_grid() {
  DenseGrid<float> g(scene_spec(), -2.0f);
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 40; ++j) g.at(CellIndex(kWallI, j, k)) = 3.0f;
  return g;
}

Pose camera_pose(const Vec3& p_world, double yaw) {
  return make_pose(p_world, yaw) * Pose(R_body_optical());
}

/// Pixel colours by intersecting each ray with the wall's front face (x = 1.5 m).
ColourSource render_wall(const Vec3& p_world, double yaw, const std::string& id) {
  ColourSource s;
  s.view_id = id;
  s.camera = CameraModel::ideal(160, 120, 1.0);
  s.T_world_camera = camera_pose(p_world, yaw);
  s.image = ImageU8(160, 120, 3, 0);
  const GridSpec spec = scene_spec();
  for (int v = 0; v < 120; ++v) {
    for (int u = 0; u < 160; ++u) {
      const Vec3 d = s.T_world_camera.linear() * s.camera.ray(Vec2(u, v));
      if (d.x() <= 0) continue;
      const Vec3 hit = p_world + d * ((kWallI * spec.cell_size - p_world.x()) / d.x());
      const CellIndex c = spec.cell_of(hit);
      if (!spec.contains(c)) continue;
      const auto rgb = wall_colour(c.y(), c.z());
      for (int ch = 0; ch < 3; ++ch) s.image.at(u, v, ch) = rgb[ch];
    }
  }
  return s;
}

std::vector<ColourSource> two_views() {
  return {render_wall(Vec3(0.3, 0.8, 0.5), 0.15, "a"),
          render_wall(Vec3(0.4, 1.3, 0.45), -0.2, "b")};
}

/// Fraction of painted cells whose mean is within `tolerance` grey levels of the wall colour.
double fraction_with_true_colour(const CellColours& cc, double tolerance) {
  std::size_t painted = 0, right = 0;
  for (std::size_t n = 0; n < cc.cells.size(); ++n) {
    if (cc.stats[n].count == 0) continue;
    ++painted;
    const CellIndex c = cc.spec.cell_of_linear(cc.cells[n]);
    const auto truth = wall_colour(c.y(), c.z());
    double worst = 0;
    for (int ch = 0; ch < 3; ++ch)
      worst = std::max(worst, std::abs(cc.stats[n].mean[ch] * 255.0 - truth[ch]));
    if (worst <= tolerance) ++right;
  }
  return painted ? double(right) / painted : 0.0;
}

TEST(CellColourStats, WelfordMatchesTwoPassVarianceFarFromZero) {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  CellColourStats st;
  std::vector<float> xs;
  for (int i = 0; i < 5000; ++i) {
    const float x = 0.9f + noise(rng);  // a large offset is where naive sums lose precision
    xs.push_back(x);
    st.add({x, x, x});
  }
  double mean = 0, ss = 0;
  for (float x : xs) mean += x;
  mean /= xs.size();
  for (float x : xs) ss += (x - mean) * (x - mean);
  const double var_grey2 = 255.0 * 255.0 * ss / (xs.size() - 1);
  EXPECT_NEAR(st.mean[0], mean, 1e-5);
  EXPECT_NEAR(st.variance_grey2(), var_grey2, 1e-3 * var_grey2);
}

TEST(ExposedCells, SolidBoxKeepsOnlyItsShell) {
  DenseGrid<float> g(scene_spec(), 0.0f);
  for (int k = 5; k < 9; ++k)
    for (int j = 5; j < 9; ++j)
      for (int i = 5; i < 9; ++i) g.at(CellIndex(i, j, k)) = 1.0f;
  std::size_t opaque = 0;
  const auto cells = exposed_opaque_cells(g, 0.5f, &opaque);
  EXPECT_EQ(opaque, 64u);
  EXPECT_EQ(cells.size(), 64u - 8u);
  EXPECT_TRUE(std::is_sorted(cells.begin(), cells.end()));
  EXPECT_TRUE(exposed_opaque_cells(g, 1.0f).empty());  // strictly above the threshold
}

TEST(ColourProjection, WallCellsReceiveTheirOwnColourFromBothViews) {
  const DenseGrid<float> g = wall_grid();
  const CellColours cc = project_colours(g, two_views(), ColourOptions{});
  EXPECT_GT(fraction_with_true_colour(cc, 0.5), 0.99);
  const ColourScore s = score_colours(cc);
  EXPECT_GT(s.cells_scored, 200u);
  EXPECT_GT(s.hit_fraction, 0.5);
}

// Learning's fat grid paints from the ground views only: include_training (and
// include_overhead) leave those sources out of the paint and of the sampled rays.
TEST(ColourProjection, LearningOnlySourcesAreLeftOutWhenAsked) {
  const DenseGrid<float> g = wall_grid();
  std::vector<ColourSource> sources = two_views();
  const CellColours ground_only = project_colours(g, {sources[0]}, ColourOptions{});
  sources[1].kind = io::ViewKind::kTraining;
  const CellColours with = project_colours(g, sources, ColourOptions{});
  ColourOptions no_training;
  no_training.include_training = false;
  const CellColours without = project_colours(g, sources, no_training);
  EXPECT_GT(with.rays, ground_only.rays);
  EXPECT_EQ(without.rays, ground_only.rays);
  EXPECT_EQ(without.rays_hit, ground_only.rays_hit);
  EXPECT_GT(score_colours(with).cells_scored, 200u);   // two images paint the wall
  EXPECT_EQ(score_colours(without).cells_scored, 0u);  // one image: no variance yet
}

// A grid painted from one view predicts another's pixels: exactly where the wall stands,
// worse with spurious cells in front, not at all with the wall carved away.
TEST(ImagePrediction, TheWallPaintedFromOneViewPredictsTheOther) {
  const std::vector<ColourSource> views = two_views();
  const ColourOptions o;
  const DenseGrid<float> g = wall_grid();
  const CellColours painted = project_colours(g, {views[0]}, o);
  const ImagePrediction right = predict_images(g, painted, {views[1]}, o);
  EXPECT_EQ(right.pixels, 160u * 120u);
  EXPECT_GT(right.predicted_fraction(), 0.5);
  EXPECT_LT(right.mean_error_grey2, 1e-6);

  DenseGrid<float> spurious = wall_grid();
  for (int k = 4; k < 16; ++k)
    for (int j = 10; j < 30; ++j) spurious.at(CellIndex(kWallI - 8, j, k)) = 3.0f;
  const CellColours painted_spurious = project_colours(spurious, {views[0]}, o);
  const ImagePrediction wrong = predict_images(spurious, painted_spurious, {views[1]}, o);
  EXPECT_GT(wrong.mean_error_grey2, 100.0);

  const DenseGrid<float> carved(scene_spec(), -2.0f);
  const ImagePrediction none =
      predict_images(carved, project_colours(carved, {views[0]}, o), {views[1]}, o);
  EXPECT_EQ(none.predicted, 0u);
  EXPECT_EQ(none.predicted_fraction(), 0.0);
  // Predicting nothing costs the image's own variance; the right grid costs less, the
  // spurious one more than the right one.
  double variance = 0;
  {
    const ImageU8& im = views[1].image;
    const std::size_t n = std::size_t(im.width) * im.height;
    for (int c = 0; c < 3; ++c) {
      double mean = 0, m2 = 0;
      for (std::size_t i = 0; i < n; ++i) mean += im.data[3 * i + c] / double(n);
      for (std::size_t i = 0; i < n; ++i) m2 += std::pow(im.data[3 * i + c] - mean, 2);
      variance += m2 / double(n) / 3.0;
    }
  }
  EXPECT_NEAR(none.mean_cost_grey2, variance, 1e-6 * variance);
  EXPECT_LT(right.mean_cost_grey2, 0.6 * none.mean_cost_grey2);
  EXPECT_GT(wrong.mean_cost_grey2, right.mean_cost_grey2);

  GridSpec other = scene_spec();
  other.dims.x() += 1;
  EXPECT_THROW((void)predict_images(DenseGrid<float>(other, 0.0f), painted, {views[1]}, o),
               ShapeError);
}

TEST(ColourProjection, SpuriousCellsInFrontOfTheWallRaiseTheVariance) {
  DenseGrid<float> g = wall_grid();
  const double clean =
      score_colours(project_colours(g, two_views(), ColourOptions{})).mean_variance;
  // A floating slab where there is nothing: each view paints it with a different background.
  for (int k = 8; k < 12; ++k)
    for (int j = 18; j < 24; ++j) g.at(CellIndex(20, j, k)) = 3.0f;
  const CellColours cc = project_colours(g, two_views(), ColourOptions{});
  EXPECT_GT(score_colours(cc).mean_variance, clean + 20.0);
  double slab_sum = 0;
  int slab_scored = 0;
  for (std::size_t n = 0; n < cc.cells.size(); ++n) {
    if (cc.spec.cell_of_linear(cc.cells[n]).x() != 20 || cc.stats[n].count < 2) continue;
    slab_sum += cc.stats[n].variance_grey2();
    ++slab_scored;
  }
  ASSERT_GT(slab_scored, 5);
  EXPECT_GT(slab_sum / slab_scored, 300.0);  // the two views paint it with different wall cells
}

TEST(ColourProjection, OccludedCellsAreNotPainted) {
  DenseGrid<float> g = wall_grid();
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 40; ++j) g.at(CellIndex(10, j, k)) = 3.0f;  // a full wall in front
  const CellColours cc = project_colours(g, two_views(), ColourOptions{});
  for (std::size_t n = 0; n < cc.cells.size(); ++n)
    if (cc.spec.cell_of_linear(cc.cells[n]).x() == kWallI) {
      EXPECT_EQ(cc.stats[n].count, 0u);
    }
}

TEST(ColourProjection, ZBufferAgreesWithTheRayWalkReference) {
  DenseGrid<float> g = wall_grid();
  for (int k = 6; k < 10; ++k)
    for (int j = 12; j < 20; ++j) g.at(CellIndex(22, j, k)) = 3.0f;  // an occluder casting gaps
  ColourOptions o;
  o.pixel_stride = 2;
  const auto views = two_views();
  const CellColours fast = project_colours(g, views, o);
  const CellColours ref = project_colours_reference(g, views, o);
  ASSERT_EQ(fast.cells, ref.cells);
  EXPECT_EQ(fast.rays, ref.rays);
  EXPECT_NEAR(double(fast.rays_hit), double(ref.rays_hit), 0.002 * ref.rays_hit);
  std::size_t both = 0, same_count = 0;
  for (std::size_t n = 0; n < ref.cells.size(); ++n) {
    if (ref.stats[n].count == 0 && fast.stats[n].count == 0) continue;
    ++both;
    if (ref.stats[n].count == fast.stats[n].count) ++same_count;
  }
  EXPECT_GT(double(same_count) / both, 0.99);
  EXPECT_NEAR(score_colours(fast).mean_variance, score_colours(ref).mean_variance,
              0.02 * score_colours(ref).mean_variance + 0.5);
}

TEST(ColourProjection, RunsAreDeterministic) {
  const DenseGrid<float> g = wall_grid();
  const auto views = two_views();
  const CellColours a = project_colours(g, views, ColourOptions{});
  const CellColours b = project_colours(g, views, ColourOptions{});
  ASSERT_EQ(a.cells, b.cells);
  for (std::size_t n = 0; n < a.cells.size(); ++n) {
    EXPECT_EQ(a.stats[n].count, b.stats[n].count);
    EXPECT_EQ(a.stats[n].m2, b.stats[n].m2);
  }
}

TEST(ColourProjection, SparseCompanionRoundTrips) {
  const CellColours cc = project_colours(wall_grid(), two_views(), ColourOptions{});
  const io::SparseColours sc = to_sparse_colours(cc);
  ASSERT_FALSE(sc.cells.empty());
  EXPECT_EQ(sc.cells.size(), score_colours(cc).cells_painted);
  test::TempDir dir;
  io::write_colours(dir.file("map.colour.evc"), sc);
  const io::SparseColours back = io::read_colours(dir.file("map.colour.evc"));
  EXPECT_EQ(back.cells, sc.cells);
  EXPECT_EQ(back.rgb, sc.rgb);
  EXPECT_EQ(back.variance, sc.variance);
}

TEST(ColourProjection, RejectsBadInput) {
  const DenseGrid<float> g = wall_grid();
  auto views = two_views();
  views[1].image = ImageU8(10, 10, 3);
  EXPECT_THROW((void)project_colours(g, views, ColourOptions{}), ShapeError);
  ColourOptions o;
  o.pixel_stride = 0;
  EXPECT_THROW((void)project_colours(g, two_views(), o), InputError);
  o = ColourOptions{};
  o.max_range_m = 0.0;
  EXPECT_THROW((void)project_colours_reference(g, two_views(), o), InputError);
}

TEST(ColourSources, UnknownViewIdIsNamed) {
  io::Dataset ds;
  ds.root = "/nowhere";
  ds.rig.cameras.resize(1);
  io::ViewRecord v;
  v.id = "v000";
  v.plain = {"plain/v000_cam0.png"};
  ds.views.push_back(v);
  ColourSourceSelection sel;
  sel.view_ids = {"v999"};
  try {
    (void)load_colour_sources(ds, sel);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("v999"), std::string::npos);
  }
  sel.view_ids = {"v000"};
  EXPECT_THROW((void)load_colour_sources(ds, sel), IoError);  // the image does not exist
}

// With a calibration's colour gammas on the data set, the plain images come corrected: camera
// 1's pixels read as the reference camera's would, camera 0's are untouched.
TEST(ColourSources, PlainImagesAreColourCorrectedByTheDataSetsGammas) {
  test::TempDir dir;
  io::Dataset ds;
  ds.root = dir.path();
  ds.rig = make_equilateral_rig({});
  io::ViewRecord v;
  v.id = "v000";
  ImageU8 raw(640, 480, 3);
  for (std::size_t i = 0; i < raw.data.size(); ++i) raw.data[i] = std::uint8_t(i % 251);
  for (int c = 0; c < 3; ++c) {
    v.plain.push_back("cam" + std::to_string(c) + ".png");
    io::write_png(ds.path(v.plain.back()), raw);
  }
  ds.views.push_back(v);
  ColourSourceSelection sel;
  const auto as_is = load_colour_sources(ds, sel);
  ds.colour_gamma = {{1, 1, 1}, {0.7, 1.3, 2.0}, {1, 1, 1}};
  const auto corrected = load_colour_sources(ds, sel);
  ASSERT_EQ(corrected.size(), 3u);
  EXPECT_EQ(as_is[1].image.data, raw.data);
  EXPECT_EQ(corrected[0].image.data, raw.data);
  ImageU8 expected = raw;
  correct_colour(expected, ds.colour_gamma[1]);
  EXPECT_NE(expected.data, raw.data);
  EXPECT_EQ(corrected[1].image.data, expected.data);
  // Sample 128 is level 128 in the blue channel (gamma 2): the reference shows
  // 255 (1 - (1 - 128/255)^(1/2)) = 75.04 there.
  ASSERT_EQ(raw.data[128], 128);
  EXPECT_EQ(corrected[1].image.data[128], 75);
}

// The training views of the chosen ground views' stops come along, painted through the
// training camera's mount and with cam0's colour correction (it shares cam0's response).
TEST(ColourSources, TrainingViewsOfTheChosenStopsComeWithTheTrainingCamera) {
  test::TempDir dir;
  io::Dataset ds;
  ds.root = dir.path();
  ds.rig = make_equilateral_rig({});
  RigCamera train;
  train.name = "train";
  train.model = CameraModel::ideal(64, 48, 1.5);
  train.T_rig_camera = make_pose(Vec3(0, 0, 0.9), 0.0, 0.5);
  ds.training_rig.cameras = {train};
  ImageU8 rig_image(640, 480, 3), train_image(64, 48, 3);
  for (std::size_t i = 0; i < train_image.data.size(); ++i)
    train_image.data[i] = std::uint8_t(i % 251);
  io::write_png(ds.path("r.png"), rig_image);
  io::write_png(ds.path("t.png"), train_image);
  for (int stop = 0; stop < 2; ++stop) {
    io::ViewRecord v;
    v.id = "g" + std::to_string(stop);
    v.stop = stop;
    v.T_world_rig = make_pose(Vec3(stop, 0, 0.5), 0.0);
    v.plain = {"r.png", "r.png", "r.png"};
    ds.views.push_back(v);
  }
  for (int stop = 0; stop < 2; ++stop) {
    io::ViewRecord v;
    v.id = "t" + std::to_string(stop);
    v.kind = io::ViewKind::kTraining;
    v.stop = stop;
    v.T_world_rig = ds.views[std::size_t(stop)].T_world_rig;
    v.plain = {"t.png"};
    ds.views.push_back(v);
  }
  ds.colour_gamma = {{0.7, 1.3, 2.0}, {1, 1, 1}, {1, 1, 1}};
  ColourSourceSelection sel;
  sel.view_ids = {"g1"};
  const auto sources = load_colour_sources(ds, sel);
  ASSERT_EQ(sources.size(), 4u);  // g1's three cameras and t1, not t0
  const ColourSource& t = sources.back();
  EXPECT_EQ(t.view_id, "t1");
  EXPECT_EQ(t.kind, io::ViewKind::kTraining);
  EXPECT_EQ(t.camera.width, 64);
  EXPECT_TRUE(t.T_world_camera.isApprox(ds.views[1].T_world_rig * train.T_rig_camera, 1e-12));
  ImageU8 expected = train_image;
  correct_colour(expected, ds.colour_gamma[0]);
  EXPECT_EQ(t.image.data, expected.data);
  sel.include_training = false;
  EXPECT_EQ(load_colour_sources(ds, sel).size(), 3u);
  sel.include_training = true;
  sel.view_ids.clear();  // every view: both training views
  EXPECT_EQ(load_colour_sources(ds, sel).size(), 8u);
}

}  // namespace
}  // namespace evg::mapper

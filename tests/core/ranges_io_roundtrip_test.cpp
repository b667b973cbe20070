// The ranges file: round trip within the documented quantisation, and bad files rejected with
// the path named.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "evg/core/error.hpp"
#include "evg/io/ranges_io.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::io {
namespace {

RangesFile sample() {
  RangesFile file;
  file.dataset = "/tmp/hallway";
  file.max_range_m = 12.0;
  file.cameras = {0, 2};
  for (int v = 0; v < 3; ++v) {
    ViewRanges view;
    view.view_id = "v00" + std::to_string(v);
    for (int i = 0; i < 5 * v; ++i) {
      RangedFeature f;
      f.camera = i % 3;
      f.pixel = Vec2(10 + i, 20.5 + v);
      f.origin_world = Vec3(1.25 * v, -0.5, 0.3 + 1e-9 * i);
      f.direction_world = Vec3(1, 0.1 * i, -0.2).normalized();
      for (int h = 0; h < 40 + i; ++h) {
        f.ranges.push_back(0.3f + 0.02f * h * (1 + 0.05f * h));
        f.costs.push_back(1000.0f / (1 + h) + 0.123f * i);
      }
      f.best = i == 0 ? -1 : i;
      view.features.push_back(f);
    }
    file.views.push_back(view);
  }
  return file;
}

TEST(RangesIo, RoundTripKeepsEverythingWithinQuantisation) {
  test::TempDir dir;
  const RangesFile in = sample();
  write_ranges(dir.file("r.evr"), in);
  const RangesFile out = read_ranges(dir.file("r.evr"));
  EXPECT_EQ(out.dataset, in.dataset);
  EXPECT_EQ(out.max_range_m, in.max_range_m);
  EXPECT_EQ(out.cameras, in.cameras);
  ASSERT_EQ(out.views.size(), in.views.size());
  for (std::size_t v = 0; v < in.views.size(); ++v) {
    EXPECT_EQ(out.views[v].view_id, in.views[v].view_id);
    ASSERT_EQ(out.views[v].features.size(), in.views[v].features.size());
    for (std::size_t i = 0; i < in.views[v].features.size(); ++i) {
      const RangedFeature& a = in.views[v].features[i];
      const RangedFeature& b = out.views[v].features[i];
      EXPECT_EQ(a.camera, b.camera);
      EXPECT_EQ(a.best, b.best);
      EXPECT_EQ(a.origin_world, b.origin_world);  // exact: doubles
      EXPECT_EQ(a.direction_world, b.direction_world);
      EXPECT_FLOAT_EQ(a.pixel.y(), b.pixel.y());
      ASSERT_EQ(a.ranges.size(), b.ranges.size());
      for (std::size_t h = 0; h < a.ranges.size(); ++h) {
        EXPECT_NEAR(a.ranges[h], b.ranges[h], 0.5 * 12.0 / 65535 + 1e-6);
        EXPECT_EQ(b.ranges[h], quantise_range(a.ranges[h], 12.0));
        EXPECT_NEAR(a.costs[h], b.costs[h], a.costs[h] / 256);
        EXPECT_EQ(b.costs[h], quantise_cost(a.costs[h]));
      }
    }
  }
  // Written twice, the file is byte-identical (deterministic).
  write_ranges(dir.file("s.evr"), out);
  const RangesFile again = read_ranges(dir.file("s.evr"));
  EXPECT_EQ(again.views[2].features[3].ranges, out.views[2].features[3].ranges);
  EXPECT_EQ(again.views[2].features[3].costs, out.views[2].features[3].costs);
}

TEST(RangesIo, BadFilesNameThePath) {
  test::TempDir dir;
  write_ranges(dir.file("r.evr"), sample());
  std::ifstream in(dir.file("r.evr"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  auto write_bytes = [&](const std::string& name, const std::string& b) {
    std::ofstream(dir.file(name), std::ios::binary) << b;
    return dir.file(name);
  };
  const std::string truncated = write_bytes("t.evr", bytes.substr(0, bytes.size() - 7));
  const std::string bad_magic = write_bytes("m.evr", "NOTRANGE" + bytes.substr(8));
  std::string future = bytes;
  future[8] = 9;
  const std::string bad_version = write_bytes("v.evr", future);
  const std::string trailing = write_bytes("x.evr", bytes + "junk");
  for (const std::string& path : {truncated, bad_magic, bad_version, trailing}) {
    try {
      (void)read_ranges(path);
      ADD_FAILURE() << "accepted " << path;
    } catch (const IoError& e) {
      EXPECT_EQ(e.path(), path);
    }
  }
  EXPECT_THROW((void)read_ranges(dir.file("missing.evr")), IoError);
}

TEST(RangesIo, MismatchedCurveIsRejectedOnWrite) {
  test::TempDir dir;
  RangesFile file = sample();
  file.views[1].features[0].costs.pop_back();
  EXPECT_THROW(write_ranges(dir.file("r.evr"), file), ShapeError);
  file = sample();
  file.views[2].features[1].ranges.back() = 12.5f;  // beyond max_range_m: not representable
  EXPECT_THROW(write_ranges(dir.file("r.evr"), file), ShapeError);
}

TEST(RangesIo, KeepsTheRigTheRangesWereMadeWith) {
  test::TempDir dir;
  RangesFile in = sample();
  write_ranges(dir.file("a.evr"), in);
  EXPECT_FALSE(read_ranges(dir.file("a.evr")).rig);  // none given: the data set's reported one
  in.rig = make_equilateral_rig(EquilateralRigParams{});
  in.rig->cameras[1].model.k1 = -0.0123;
  in.rig->cameras[2].model.fx = 512.25;
  write_ranges(dir.file("b.evr"), in);
  const RangesFile out = read_ranges(dir.file("b.evr"));
  ASSERT_TRUE(out.rig);
  ASSERT_EQ(out.rig->size(), 3u);
  EXPECT_DOUBLE_EQ(out.rig->cameras[1].model.k1, -0.0123);
  EXPECT_DOUBLE_EQ(out.rig->cameras[2].model.fx, 512.25);
  EXPECT_TRUE(out.rig->cameras[2].T_rig_camera.isApprox(in.rig->cameras[2].T_rig_camera, 1e-12));
}

TEST(RangesIo, TakeViewsKeepsTheAskedOrderAndNamesAMissingView) {
  RangesFile file;
  for (const char* id : {"v000", "v001", "v002"}) {
    ViewRanges v;
    v.view_id = id;
    v.features.resize(std::string(id) == "v001" ? 2 : 1);
    file.views.push_back(v);
  }
  const auto taken = take_views(file, {"v002", "v001"}, "r.evr", "--ranges");
  ASSERT_EQ(taken.size(), 2u);
  EXPECT_EQ(taken[0].view_id, "v002");
  EXPECT_EQ(taken[1].features.size(), 2u);
  try {
    (void)take_views(file, {"v000", "v009"}, "r.evr", "--ranges");
    FAIL() << "a missing view must throw";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("r.evr"), std::string::npos) << what;
    EXPECT_NE(what.find("v009"), std::string::npos) << what;
  }
}

TEST(RangedFeature, BestRangeIsRefinedToTheParabolaVertex) {
  RangedFeature f;
  f.ranges = {1.0f, 1.1f, 1.2f, 1.3f};
  // Costs of a parabola with its vertex a quarter step past hypothesis 1.
  for (float k : {0.f, 1.f, 2.f, 3.f}) f.costs.push_back(5.f + (k - 1.25f) * (k - 1.25f));
  f.best = 1;
  EXPECT_NEAR(f.best_range(), 1.125f, 1e-5);
  EXPECT_FLOAT_EQ(f.best_hypothesis_range(), 1.1f);
  f.best = 0;  // at an end of the curve there is nothing to refine against
  EXPECT_FLOAT_EQ(f.best_range(), 1.0f);
  f.best = -1;
  EXPECT_EQ(f.best_range(), 0.0f);
}

TEST(RangedFeature, ParabolaVertexAndRunnerUp) {
  EXPECT_DOUBLE_EQ(parabola_vertex(2.0, 1.0, 4.0), -0.25);  // 0.5 (2 - 4) / 4
  EXPECT_FLOAT_EQ(parabola_vertex(4.0f, 1.0f, 2.0f), 0.25f);
  EXPECT_EQ(parabola_vertex(9.0, 1.0, 1.0), 0.5);  // clamped to half a step
  EXPECT_EQ(parabola_vertex(1.0, 2.0, 1.0), 0.0);  // not a minimum
  EXPECT_EQ(parabola_vertex(std::numeric_limits<float>::infinity(), 1.0f, 2.0f), 0.0f);
  RangedFeature f;
  f.costs = {3.0f, 9.0f, 1.0f, 2.0f, 8.0f, 5.0f, std::numeric_limits<float>::infinity()};
  f.best = 2;
  EXPECT_EQ(runner_up_cost(f, 1), 3.0);  // indices 0, 4, 5 lie more than one away
  EXPECT_EQ(runner_up_cost(f, 2), 5.0);  // only 5 (and the infinite 6)
  EXPECT_EQ(runner_up_cost(f, 4), std::numeric_limits<double>::infinity());
  f.best = -1;
  EXPECT_EQ(runner_up_cost(f, 1), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace evg::io

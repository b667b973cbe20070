#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/dataset.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::io {
namespace {
Dataset sample() {
  Dataset d;
  d.name = "t";
  d.seed = 42;
  d.grid.dims = CellIndex(8, 8, 4);
  d.floor_z = 0.01;
  d.rig = make_equilateral_rig({});
  d.rig.cameras[1].model.k1 = -0.05;
  ViewRecord v;
  v.id = "v000";
  v.stop = 0;
  v.heading_rad = 1.5;
  v.T_world_rig = make_pose(Vec3(1, 2, 0.5), 0.3, 0.01, -0.02);
  v.textured = {"a0.png", "a1.png", "a2.png"};
  v.plain = {"b0.png", "b1.png", "b2.png"};
  d.views.push_back(v);
  v.id = "o000";
  v.kind = ViewKind::kOverhead;
  v.textured.clear();
  d.views.push_back(v);
  return d;
}
}  // namespace

TEST(DatasetIo, RoundTrips) {
  test::TempDir tmp;
  const Dataset d = sample();
  write_dataset(tmp.path(), d);
  const Dataset r = read_dataset(tmp.path());
  EXPECT_EQ(r.root, tmp.path());
  EXPECT_EQ(r.seed, 42u);
  EXPECT_EQ(r.grid, d.grid);
  ASSERT_EQ(r.rig.size(), 3u);
  EXPECT_DOUBLE_EQ(r.rig.cameras[1].model.k1, -0.05);
  EXPECT_TRUE(r.rig.cameras[2].T_rig_camera.isApprox(d.rig.cameras[2].T_rig_camera, 1e-12));
  ASSERT_EQ(r.views.size(), 2u);
  EXPECT_TRUE(r.views[0].T_world_rig.isApprox(d.views[0].T_world_rig, 1e-12));
  EXPECT_EQ(r.views[1].kind, ViewKind::kOverhead);
  EXPECT_TRUE(r.views[1].textured.empty());
  EXPECT_EQ(r.path(r.views[0].plain[2]), tmp.path() + "/b2.png");
}

/// sample() with a training camera and its view of stop 0.
Dataset with_training_view() {
  Dataset d = sample();
  RigCamera train;
  train.name = "train";
  train.model = CameraModel::ideal(320, 240, 1.5);
  train.T_rig_camera = make_pose(Vec3(0, 0, 0.9), 0.0, 0.5);
  d.training_rig.cameras = {train};
  ViewRecord v;
  v.id = "v002";
  v.kind = ViewKind::kTraining;
  v.stop = 0;
  v.T_world_rig = d.views[0].T_world_rig;
  v.plain = {"t0.png"};
  d.views.push_back(v);
  return d;
}

std::string refusal_key(const std::string& dir) {
  try {
    (void)read_dataset(dir);
  } catch (const InputError& e) {
    return e.key();
  }
  return "(none)";
}

TEST(DatasetIo, ATrainingViewRoundTripsWithItsOneCamera) {
  test::TempDir tmp;
  const Dataset d = with_training_view();
  write_dataset(tmp.path(), d);
  const Dataset r = read_dataset(tmp.path());
  EXPECT_EQ(r.schema_version, 3);
  ASSERT_EQ(r.training_rig.size(), 1u);
  EXPECT_EQ(r.training_rig.cameras[0].name, "train");
  EXPECT_EQ(r.training_rig.cameras[0].model.width, 320);
  EXPECT_TRUE(r.training_rig.cameras[0].T_rig_camera.isApprox(
      d.training_rig.cameras[0].T_rig_camera, 1e-12));
  ASSERT_EQ(r.views.size(), 3u);
  EXPECT_EQ(r.views[2].kind, ViewKind::kTraining);
  EXPECT_EQ(r.views[2].stop, 0);
  EXPECT_EQ(&r.rig_of(r.views[2]), &r.training_rig);
  EXPECT_EQ(&r.rig_of(r.views[0]), &r.rig);
  EXPECT_EQ(&r.rig_of(r.views[1]), &r.rig);
  // Without one, the key is absent (what older readers saw).
  test::TempDir plain;
  write_dataset(plain.path(), sample());
  std::ifstream in(plain.file("dataset.json"));
  EXPECT_FALSE(nlohmann::json::parse(in).contains("training_rig"));
}

TEST(DatasetIo, ATrainingViewNeedsTheTrainingRigItsStopAndOneImage) {
  test::TempDir tmp;
  Dataset d = with_training_view();
  d.training_rig.cameras.clear();
  write_dataset(tmp.path(), d);
  EXPECT_EQ(refusal_key(tmp.path()), "views[2].kind");
  d = with_training_view();
  d.views[2].stop = -1;
  write_dataset(tmp.path(), d);
  EXPECT_EQ(refusal_key(tmp.path()), "views[2].stop");
  d = with_training_view();
  d.views[2].plain = {"a.png", "b.png", "c.png"};  // the rig's count is not the training camera's
  write_dataset(tmp.path(), d);
  EXPECT_EQ(refusal_key(tmp.path()), "views[2].plain");
  d = with_training_view();
  d.training_rig.cameras.push_back(d.training_rig.cameras[0]);
  write_dataset(tmp.path(), d);
  EXPECT_EQ(refusal_key(tmp.path()), "training_rig.cameras");
  d = with_training_view();
  d.views[2].textured = {"x.png"};
  write_dataset(tmp.path(), d);
  EXPECT_EQ(refusal_key(tmp.path()), "views[2].textured");
}

TEST(DatasetIo, TruthRoundTrips) {
  test::TempDir tmp;
  std::filesystem::create_directories(tmp.file("truth"));
  DatasetTruth t;
  t.rig = make_equilateral_rig({});
  t.cameras.resize(3);
  t.cameras[2].gamma = Vec3(1.1, 0.9, 1.2);
  t.pose_noise.jitter_m = 0.01;
  t.material_names = {"carpet", "door"};
  t.instance_names = {"floor", "door1", "plant3"};
  t.views.push_back({"v000",
                     make_pose(Vec3(1, 1, 1), 1),
                     {"d0.exr", "d1.exr", "d2.exr"},
                     {"m0.png", "m1.png", "m2.png"},
                     {"i0.png", "i1.png", "i2.png"}});
  t.occupancy = "truth/occupancy.evg";
  write_truth(tmp.path(), t);
  const DatasetTruth r = read_truth(tmp.path());
  EXPECT_TRUE(r.cameras[2].gamma.isApprox(t.cameras[2].gamma));
  EXPECT_DOUBLE_EQ(r.pose_noise.jitter_m, 0.01);
  EXPECT_EQ(r.material_names, t.material_names);
  EXPECT_EQ(r.instance_names, t.instance_names);
  EXPECT_EQ(r.views[0].depth[0], "d0.exr");
  EXPECT_EQ(r.views[0].instance, t.views[0].instance);
}

// A training view's truth holds the training camera's one image of each kind; without a
// training camera, one image for a rig of three is refused.
TEST(DatasetIo, TruthOfATrainingViewHoldsOneImageOfEachKind) {
  test::TempDir tmp;
  std::filesystem::create_directories(tmp.file("truth"));
  DatasetTruth t;
  t.rig = make_equilateral_rig({});
  t.cameras.resize(3);
  t.training_rig.cameras = {t.rig.cameras[0]};
  t.training_rig.cameras[0].name = "train";
  t.views.push_back({"v000", Pose::Identity(), {"d.exr"}, {"m.png"}, {"i.png"}});
  write_truth(tmp.path(), t);
  const DatasetTruth r = read_truth(tmp.path());
  ASSERT_EQ(r.training_rig.size(), 1u);
  EXPECT_EQ(r.training_rig.cameras[0].name, "train");
  EXPECT_EQ(r.views[0].depth, std::vector<std::string>{"d.exr"});
  t.training_rig.cameras.clear();
  write_truth(tmp.path(), t);
  try {
    (void)read_truth(tmp.path());
    FAIL() << "one image for three cameras was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "views[0].depth");
  }
}

/// truth.json of sample()-like truth, written and then edited as JSON by `edit`.
template <class Edit>
std::string truth_edited(const test::TempDir& tmp, Edit edit) {
  std::filesystem::create_directories(tmp.file("truth"));
  DatasetTruth t;
  t.rig = make_equilateral_rig({});
  t.cameras.resize(3);
  t.instance_names = {"wall"};
  t.views.push_back({"v000",
                     Pose::Identity(),
                     {"d0.exr", "d1.exr", "d2.exr"},
                     {"m0.png", "m1.png", "m2.png"},
                     {"i0.png", "i1.png", "i2.png"}});
  write_truth(tmp.path(), t);
  const std::string file = tmp.file("truth/truth.json");
  std::ifstream in(file);
  nlohmann::json j = nlohmann::json::parse(in);
  edit(j);
  std::ofstream(file) << j.dump();
  return file;
}

// A data set from before instance images (schema 1) still reads, with no instance images.
TEST(DatasetIo, SchemaOneTruthReadsWithoutInstanceImages) {
  test::TempDir tmp;
  truth_edited(tmp, [](nlohmann::json& j) {
    j["schema_version"] = 1;
    j.erase("instance_names");
    j["views"][0].erase("instance");
  });
  const DatasetTruth r = read_truth(tmp.path());
  EXPECT_TRUE(r.instance_names.empty());
  EXPECT_TRUE(r.views.at(0).instance.empty());
  EXPECT_EQ(r.views[0].material.size(), 3u);
}

TEST(DatasetIo, SchemaTwoTruthWithoutInstanceKeysIsRefusedNamingThem) {
  test::TempDir tmp;
  const std::string file = truth_edited(tmp, [](nlohmann::json& j) { j.erase("instance_names"); });
  try {
    read_truth(tmp.path());
    FAIL() << "truth without instance_names accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "instance_names");
    EXPECT_EQ(e.file(), file);
  }
  truth_edited(tmp, [](nlohmann::json& j) { j["views"][0].erase("instance"); });
  try {
    read_truth(tmp.path());
    FAIL() << "a view without instance images accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "views[0].instance");
  }
  truth_edited(tmp, [](nlohmann::json& j) { j["views"][0]["instance"] = {"i0.png"}; });
  try {
    read_truth(tmp.path());
    FAIL() << "one instance image for three cameras accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "views[0].instance");
  }
}

TEST(DatasetIo, MissingKeyIsNamed) {
  test::TempDir tmp;
  std::ofstream(tmp.file("dataset.json"))
      << R"({"format":"evgrid-dataset","schema_version":1,"name":"x"})";
  try {
    read_dataset(tmp.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "seed");
    EXPECT_EQ(e.file(), tmp.file("dataset.json"));
  }
}

TEST(DatasetIo, NewerSchemaIsRejected) {
  test::TempDir tmp;
  std::ofstream(tmp.file("dataset.json")) << R"({"format":"evgrid-dataset","schema_version":99})";
  EXPECT_THROW(read_dataset(tmp.path()), InputError);
}

TEST(DatasetIo, ImageCountMustMatchCameras) {
  test::TempDir tmp;
  Dataset d = sample();
  d.views[0].plain.pop_back();
  write_dataset(tmp.path(), d);
  try {
    read_dataset(tmp.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "views[0].plain");
  }
}

/// Writes sample() with one top-level key replaced by `value` (issue 16: a mistyped
/// dataset.json was exit 70 with the JSON library's text).
std::string dataset_with(const test::TempDir& tmp, const std::string& key,
                         const std::string& value) {
  write_dataset(tmp.path(), sample());
  std::ifstream in(tmp.file("dataset.json"));
  nlohmann::json j = nlohmann::json::parse(in);
  j[key] = nlohmann::json::parse(value);
  std::ofstream(tmp.file("dataset.json")) << j.dump();
  return tmp.file("dataset.json");
}

TEST(DatasetIo, ViewsThatAreNoArrayAreAnInputErrorNamingViews) {
  test::TempDir tmp;
  const std::string file = dataset_with(tmp, "views", "5");
  try {
    read_dataset(tmp.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "views");
    EXPECT_EQ(e.file(), file);
  }
}

TEST(DatasetIo, AViewThatIsNoObjectIsAnInputErrorNamingIt) {
  test::TempDir tmp;
  dataset_with(tmp, "views", "[7]");
  try {
    read_dataset(tmp.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "views[0]");
  }
}

TEST(DatasetIo, AMistypedRigIsAnInputErrorNamingTheFile) {
  test::TempDir tmp;
  const std::string file = dataset_with(tmp, "rig", "[1, 2]");
  try {
    read_dataset(tmp.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
  }
}

TEST(StagingDir, NothingAppearsUnlessCommitted) {
  test::TempDir tmp;
  const std::string out = tmp.file("run");
  {
    StagingDir s(out);
    std::ofstream(s.path() + "/x") << "1";
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  {
    StagingDir s(out);
    std::ofstream(s.path() + "/x") << "2";
    s.commit();
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/x"));
}

}  // namespace evg::io

// Model files through assimp: OBJ with an image texture, PLY, placement, closedness.
#include "evg/sim/scene_mesh_loader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/scene_solids.hpp"
#include "evg/test/temp_dir.hpp"

namespace evg::sim {
namespace {

/// A unit cube [0, 1]^3 with per-face uvs (24 vertices), counter-clockwise from outside.
std::string cube_obj(const std::string& mtl) {
  std::string s = mtl.empty() ? "" : "mtllib " + mtl + "\nusemtl painted\n";
  const int faces[6][4][3] = {
      {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
      {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
      {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}};
  const char* uv[4] = {"0 0", "1 0", "1 1", "0 1"};
  for (const auto& f : faces)
    for (int k = 0; k < 4; ++k)
      s += "v " + std::to_string(f[k][0]) + " " + std::to_string(f[k][1]) + " " +
           std::to_string(f[k][2]) + "\nvt " + uv[k] + "\n";
  for (int f = 0; f < 6; ++f) {
    const int b = 4 * f + 1;
    auto vi = [](int i) { return std::to_string(i) + "/" + std::to_string(i); };
    s += "f " + vi(b) + " " + vi(b + 1) + " " + vi(b + 2) + " " + vi(b + 3) + "\n";
  }
  return s;
}

/// A regular-ish tetrahedron as ASCII PLY.
const char* kTetraPly =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

/// The same tetrahedron as glTF 2.0 with its buffer embedded as a data URI (y-up by the spec).
const char* kTetraGltf =
    R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"buffers":[{"byteLength":72,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAACAAEAAAABAAMAAAADAAIAAQACAAMA"}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":24}],"accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,1]},{"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}]})";

Eigen::AlignedBox3d bounds(const Mesh& m) {
  Eigen::AlignedBox3d box;
  for (const auto& v : m.vertices) box.extend(v.cast<double>());
  return box;
}

class MeshLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir_.file("cube.obj")) << cube_obj("cube.mtl");
    std::ofstream(dir_.file("cube.mtl")) << "newmtl painted\nKd 0.5 0.5 0.5\nmap_Kd tex.png\n";
    io::write_png(dir_.file("tex.png"), ImageU8(8, 4, 3, 200));
    std::ofstream(dir_.file("tetra.ply")) << kTetraPly;
  }
  test::TempDir dir_;
};

TEST_F(MeshLoader, ObjWithTextureIsAClosedUvMappedSolid) {
  const LoadedModel m = load_model(dir_.file("cube.obj"), {});
  ASSERT_EQ(m.meshes.size(), 1u);
  const Mesh& cube = m.meshes[0];
  EXPECT_EQ(cube.triangles.size(), 12u);
  EXPECT_EQ(cube.uvs.size(), cube.vertices.size());
  EXPECT_TRUE(cube.solid);  // closed once seams are welded by position
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-6);
  ASSERT_EQ(m.textures.size(), 1u);
  EXPECT_EQ(m.textures[0].width, 8);
  const Material& mat = m.materials[std::size_t(cube.material)];
  EXPECT_EQ(mat.pattern, Pattern::kImage);
  EXPECT_EQ(mat.texture, 0);
}

TEST_F(MeshLoader, PlacementScalesTurnsAndMoves) {
  ModelPlacement place;
  place.scale = 2.0;
  place.T_world_model = make_pose(Vec3(5, 5, 1), M_PI / 2);
  const auto b = bounds(load_model(dir_.file("cube.obj"), place).meshes[0]);
  EXPECT_TRUE(b.min().isApprox(Vec3(3, 5, 1), 1e-5));
  EXPECT_TRUE(b.max().isApprox(Vec3(5, 7, 3), 1e-5));
  place = ModelPlacement{};
  place.y_up = true;  // model +y becomes world +z
  const auto t = bounds(load_model(dir_.file("tetra.ply"), place).meshes[0]);
  EXPECT_NEAR(t.max().z(), 1.0, 1e-6);
  EXPECT_NEAR(t.min().y(), -1.0, 1e-6);
}

TEST_F(MeshLoader, PlyTetrahedron) {
  const LoadedModel m = load_model(dir_.file("tetra.ply"), {});
  ASSERT_EQ(m.meshes.size(), 1u);
  EXPECT_EQ(m.meshes[0].triangles.size(), 4u);
  EXPECT_TRUE(m.meshes[0].solid);
  EXPECT_NEAR(signed_volume(m.meshes[0]), 1.0 / 6.0, 1e-6);
  EXPECT_TRUE(m.textures.empty());
}

TEST_F(MeshLoader, GltfTetrahedronTurnedZUp) {
  std::ofstream(dir_.file("tetra.gltf")) << kTetraGltf;
  ModelPlacement place;
  place.y_up = true;
  const LoadedModel m = load_model(dir_.file("tetra.gltf"), place);
  ASSERT_EQ(m.meshes.size(), 1u);
  EXPECT_EQ(m.meshes[0].triangles.size(), 4u);
  EXPECT_TRUE(m.meshes[0].solid);
  EXPECT_NEAR(signed_volume(m.meshes[0]), 1.0 / 6.0, 1e-6);
  const auto b = bounds(m.meshes[0]);
  EXPECT_NEAR(b.max().z(), 1.0, 1e-6);  // glTF +y is up
  EXPECT_NEAR(b.min().y(), -1.0, 1e-6);
}

TEST_F(MeshLoader, OpenMeshIsNotSolid) {
  std::ofstream(dir_.file("quad.obj")) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  const LoadedModel m = load_model(dir_.file("quad.obj"), {});
  EXPECT_EQ(m.meshes[0].triangles.size(), 2u);
  EXPECT_FALSE(m.meshes[0].solid);
}

TEST_F(MeshLoader, MissingTextureNamesItsPath) {
  std::ofstream(dir_.file("cube.mtl")) << "newmtl painted\nmap_Kd gone.png\n";
  try {
    (void)load_model(dir_.file("cube.obj"), {});
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(e.path().find("gone.png"), std::string::npos);
  }
}

TEST_F(MeshLoader, ThroughASceneFile) {
  std::filesystem::create_directories(dir_.file("scenes"));
  const std::string path = dir_.file("scenes/m.scene");
  std::ofstream(path) << "materials: [{name: grey}]\nobjects:\n"
                         "  - {type: mesh, name: c, file: ../cube.obj, position: [1, 2]}\n"
                         "  - {type: mesh, name: t, file: ../tetra.ply, position: [3, 2], "
                         "material: grey, base_m: 0.5}\n";
  const Scene s = load_scene(path);
  ASSERT_EQ(s.world.meshes.size(), 2u);
  EXPECT_EQ(s.world.meshes[0].name, "c/0");
  const Material& cm = s.world.materials[std::size_t(s.world.meshes[0].material)];
  EXPECT_EQ(cm.name, "c/painted");
  EXPECT_EQ(cm.pattern, Pattern::kImage);
  EXPECT_EQ(s.world.textures.size(), 1u);
  EXPECT_EQ(s.world.meshes[1].material, s.world.material_index("grey"));
  EXPECT_NEAR(bounds(s.world.meshes[1]).min().z(), 0.5, 1e-6);
  EXPECT_EQ(s.world.objects, (std::vector<std::string>{"c", "t"}));  // one instance a file
  EXPECT_EQ(s.world.meshes[0].object, 0);
  EXPECT_EQ(s.world.meshes[1].object, 1);
}

TEST_F(MeshLoader, SolidTrueOnAnOpenMeshIsAnError) {
  std::ofstream(dir_.file("quad.obj")) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  const std::string path = dir_.file("q.scene");
  std::ofstream(path) << "materials: [{name: grey}]\nobjects:\n"
                         "  - {type: mesh, file: quad.obj, position: [0, 0], solid: true}\n";
  try {
    (void)load_scene(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "objects[0].solid");
  }
}

}  // namespace
/// The tetrahedron as binary PLY with vertex 2's y replaced by `bad` (issue 16: NaN vertices in
/// a model were accepted silently).
std::string tetra_binary_ply(float bad) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement face 4\n"
      "property list uchar int vertex_indices\nend_header\n";
  const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, bad, 0}, {0, 0, 1}};
  s.append(reinterpret_cast<const char*>(v), sizeof v);
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& face : f) {
    s.push_back(char(3));
    s.append(reinterpret_cast<const char*>(face), sizeof face);
  }
  return s;
}

TEST_F(MeshLoader, NanOrInfiniteVertexIsRefusedNamingFileAndVertex) {
  for (const float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    std::ofstream(dir_.file("bad.ply"), std::ios::binary) << tetra_binary_ply(bad);
    try {
      (void)load_model(dir_.file("bad.ply"), {});
      ADD_FAILURE() << "accepted a vertex of " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir_.file("bad.ply"));
      EXPECT_NE(e.key().find("vertex"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
    }
  }
  std::ofstream(dir_.file("good.ply"), std::ios::binary) << tetra_binary_ply(1.0f);
  EXPECT_EQ(load_model(dir_.file("good.ply"), {}).meshes.size(), 1u);
}

}  // namespace evg::sim

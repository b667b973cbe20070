// The fast renderer against its single-ray reference, determinism across thread counts,
// single-ray queries, texture antialiasing and bad input.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>

#include "evg/core/error.hpp"
#include "evg/sim/render.hpp"
#include "render_test_world.hpp"

namespace evg::sim {
namespace {

using test::box_mesh;
using test::look_at;
using test::paint;
using test::quad_mesh;

Material checker(double scale_m) {
  Material m = paint("checker", {0.9, 0.8, 0.7});
  m.pattern = Pattern::kChecker;
  m.colour2 = {0.1, 0.2, 0.3};
  m.scale_m = scale_m;
  return m;
}

// A small corridor: checker floor, two walls, a box, two lights.
World corridor() {
  World world;
  world.materials = {checker(0.1), paint("wall", {0.7, 0.7, 0.6}), paint("box", {0.3, 0.5, 0.8})};
  world.meshes = {quad_mesh({2, 0, 0}, {3, 0, 0}, {0, 1, 0}, 0, "floor"),
                  quad_mesh({2, 1, 1}, {3, 0, 0}, {0, 0, 1}, 1, "left"),
                  quad_mesh({2, -1, 1}, {3, 0, 0}, {0, 0, -1}, 1, "right"),
                  box_mesh({1.5, -0.6, 0}, {1.9, -0.2, 0.5}, 2, "box")};
  world.objects = {"floor", "walls", "box"};  // the two walls are one object
  for (int m : {0, 1, 2, 3}) world.meshes[std::size_t(m)].object = std::max(0, m - 1);
  Light a, b;
  a.position = {1, 0, 1.8};
  b.position = {3.5, 0.5, 1.8};
  b.colour = {1.0, 0.9, 0.8};
  world.lights = {a, b};
  return world;
}

struct View {
  CameraModel model = CameraModel::ideal(80, 60, 1.1);
  Pose T_world_camera = look_at({0, 0.1, 0.5}, {3, 0, 0.3});
  Pose T_world_projector = look_at({0, 0.0, 0.45}, {3, 0, 0.3});
  ProjectorParams projector;
  View() {
    model.k1 = 0.05;
    model.cx += 1.7;
    projector.pattern_px = 256;
  }
};

// Fraction of samples that differ by more than `tolerance`.
template <class T>
double mismatch_fraction(const std::vector<T>& a, const std::vector<T>& b, double tolerance) {
  EXPECT_EQ(a.size(), b.size());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    bad += std::abs(double(a[i]) - double(b[i])) > tolerance;
  return double(bad) / double(std::max<std::size_t>(1, a.size()));
}

TEST(RenderConsistency, PacketsMatchTheSingleRayReference) {
  const World world = corridor();
  const View v;
  for (bool packets : {true, false}) {
    RenderSettings settings;
    settings.packets = packets;
    const Renderer renderer(world, settings);
    const LinearImages fast =
        renderer.render_linear(v.model, v.T_world_camera, v.T_world_projector, v.projector);
    const LinearImages ref = renderer.render_linear_reference(v.model, v.T_world_camera,
                                                              v.T_world_projector, v.projector);
    // Packet and single-ray traversal may round a hit differently in the last bits only.
    EXPECT_LT(mismatch_fraction(fast.depth.data, ref.depth.data, 1e-4), 0.002);
    EXPECT_LT(mismatch_fraction(fast.material.data, ref.material.data, 0), 0.002);
    EXPECT_LT(mismatch_fraction(fast.instance.data, ref.instance.data, 0), 0.002);
    EXPECT_LT(mismatch_fraction(fast.plain.data, ref.plain.data, 1e-4), 0.002);
    EXPECT_LT(mismatch_fraction(fast.textured.data, ref.textured.data, 1e-4), 0.002);
  }
}

TEST(RenderConsistency, IdenticalBytesWhateverTheThreadCount) {
  const World world = corridor();
  const View v;
  RenderCamera camera;
  camera.model = v.model;
  camera.T_world_camera = v.T_world_camera;
  camera.imperfections.gamma = {0.9, 1.0, 1.2};
  camera.imperfections.noise_sigma = 1.5;
  camera.imperfections.blur_x_px = 0.5;
  camera.imperfections.blur_y_px = 0.3;
  camera.noise_seed = 1234;
  auto render = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const Renderer renderer(world);
    return renderer.render(camera, v.T_world_projector, v.projector);
  };
  const RenderedImages one = render(1), two = render(2), again = render(2);
  for (const RenderedImages* other : {&two, &again}) {
    EXPECT_EQ(one.textured.data, other->textured.data);
    EXPECT_EQ(one.plain.data, other->plain.data);
    EXPECT_EQ(one.depth.data, other->depth.data);
    EXPECT_EQ(one.material.data, other->material.data);
    EXPECT_EQ(one.instance.data, other->instance.data);
  }
  // The two lightings carry independent noise, and a new seed changes it.
  EXPECT_NE(one.textured.data, one.plain.data);
  camera.noise_seed = 1235;
  EXPECT_NE(render(2).plain.data, one.plain.data);
}

TEST(RenderConsistency, PlainOnlyWithoutAProjectorPose) {
  const World world = corridor();
  const Renderer renderer(world);
  RenderCamera camera;
  camera.model = View().model;
  camera.T_world_camera = View().T_world_camera;
  const RenderedImages out = renderer.render(camera, std::nullopt, ProjectorParams{});
  EXPECT_TRUE(out.textured.empty());
  EXPECT_EQ(out.plain.width, camera.model.width);
  EXPECT_EQ(out.plain.channels, 3);
  EXPECT_EQ(out.depth.channels, 1);
}

TEST(RenderConsistency, IntersectFindsTheClosestTriangle) {
  const World world = corridor();
  const Renderer renderer(world);
  const auto floor = renderer.intersect({1, 0.3, 2}, {0, 0, -3});  // not unit on purpose
  ASSERT_TRUE(floor);
  EXPECT_NEAR(floor->distance, 2.0, 1e-5);
  EXPECT_EQ(floor->mesh, 0);
  EXPECT_GE(floor->triangle, 0);
  EXPECT_NEAR(std::abs(floor->normal.z()), 1.0, 1e-6);
  const auto box = renderer.intersect({1.7, -0.4, 3}, {0, 0, -1});
  ASSERT_TRUE(box);
  EXPECT_EQ(box->mesh, 3);
  EXPECT_NEAR(box->distance, 2.5, 1e-5);
  EXPECT_NEAR(box->normal.z(), 1.0, 1e-6);  // the box's top, outward by winding
  EXPECT_FALSE(renderer.intersect({1, 0.3, 2}, {0, 0, 1}));
  EXPECT_FALSE(renderer.intersect({1, 0.3, 2}, {0, 0, -1}, 1.5));
  EXPECT_FALSE(renderer.intersect({1, 0.3, 2}, {0, 0, 0}));
}

TEST(RenderConsistency, FootprintSamplingTamesFineTextureAliasing) {
  World world;
  world.materials = {checker(0.004)};  // cells far below a pixel's footprint
  world.meshes = {quad_mesh({0, 0, 0}, {5, 0, 0}, {0, 5, 0}, 0, "floor")};
  world.ambient = 1.0;
  const CameraModel model = CameraModel::ideal(64, 48, 1.0);
  const Pose T = look_at({0, 0, 2}, {0.01, 0, 0});
  auto spread = [&](int samples) {
    RenderSettings settings;
    settings.albedo_samples = samples;
    const LinearImages out = Renderer(world, settings).render_linear(model, T, std::nullopt, {});
    double sum = 0, sum2 = 0;
    for (int i = 0; i < 64 * 48; ++i)
      sum += out.plain.data[3 * i], sum2 += std::pow(out.plain.data[3 * i], 2);
    const double mean = sum / (64 * 48);
    EXPECT_NEAR(mean, 0.5, 0.05);  // the true average of the two checker colours (0.9, 0.1)
    return std::sqrt(sum2 / (64 * 48) - mean * mean);
  };
  const double point = spread(1), filtered = spread(4);
  EXPECT_GT(point, 0.3);
  EXPECT_LT(filtered, 0.7 * point);  // 4 independent samples would give 0.5
}

TEST(RenderConsistency, ImageTexturesFollowUvAndFootprintSamplesShiftUv) {
  World world;
  Material m = paint("poster", {0.5, 0.5, 0.5});
  m.pattern = Pattern::kImage;
  m.texture = 0;
  world.materials = {m};
  ImageU8 texture(8, 8, 3);
  const int colours[4][3] = {{230, 20, 20}, {20, 230, 20}, {20, 20, 230}, {230, 230, 230}};
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c) texture.at(x, y, c) = colours[(x >= 4) + 2 * (y >= 4)][c];
  world.textures = {texture};
  Mesh poster = quad_mesh({0, 0, 2}, {0.5, 0, 0}, {0, 0.5, 0}, 0, "poster");
  poster.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // u = x + 0.5, v = y + 0.5 on the quad
  world.meshes = {poster};
  world.ambient = 1.0;
  const CameraModel model = CameraModel::ideal(64, 64, 0.6);
  auto render = [&](int samples) {
    RenderSettings settings;
    settings.albedo_samples = samples;
    return Renderer(world, settings).render_linear(model, Pose::Identity(), std::nullopt, {});
  };
  const LinearImages point = render(1), filtered = render(4);
  int interior = 0, blended = 0;
  for (int y = 1; y < 63; ++y)
    for (int x = 1; x < 63; ++x) {
      if (point.material.at(x, y) != 0) continue;
      const Vec3 d = model.ray(Vec2(x, y));
      const Vec3 p = d * (point.depth.at(x, y) / d.z());
      const Eigen::Vector2f uv(float(p.x() + 0.5), float(p.y() + 0.5));
      const Vec3 expected = surface_albedo(world, m, p, Vec3(0, 0, -1), uv);
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(point.plain.at(x, y, c), expected[c], 1e-4);
      const bool inside = std::abs(uv.x() - 0.5f) > 0.1f && std::abs(uv.y() - 0.5f) > 0.1f &&
                          uv.minCoeff() > 0.1f && uv.maxCoeff() < 0.9f;
      for (int c = 0; c < 3; ++c) {
        float lo = 1, hi = 0;  // a box filter over the pixel stays within its neighbours
        for (int j = -1; j <= 1; ++j)
          for (int i = -1; i <= 1; ++i)
            if (point.material.at(x + i, y + j) == 0)
              lo = std::min(lo, point.plain.at(x + i, y + j, c)),
              hi = std::max(hi, point.plain.at(x + i, y + j, c));
        EXPECT_GE(filtered.plain.at(x, y, c), lo - 1e-4f);
        EXPECT_LE(filtered.plain.at(x, y, c), hi + 1e-4f);
        if (inside) {
          EXPECT_NEAR(filtered.plain.at(x, y, c), point.plain.at(x, y, c), 1e-4);
        }
      }
      interior += inside;
      blended += std::abs(filtered.plain.at(x, y) - point.plain.at(x, y)) > 0.01f;
    }
  EXPECT_GT(interior, 500);
  // Bilinear texels are ramps, which a box filter leaves unchanged: only pixels at the ramps'
  // kinks change, and only if the samples really move in uv.
  EXPECT_GT(blended, 4);
}

TEST(RenderConsistency, BadWorldsAndCamerasAreRejected) {
  World world = corridor();
  world.meshes[1].material = 7;
  try {
    Renderer renderer(world);
    FAIL() << "bad material accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.key().find("meshes[1]"), std::string::npos);
  }
  world = corridor();
  world.meshes[2].triangles.push_back({0, 1, 9});
  EXPECT_THROW(Renderer{world}, InputError);
  RenderSettings settings;
  settings.albedo_samples = 3;
  const World good = corridor();
  EXPECT_THROW(Renderer(good, settings), InputError);
  const Renderer renderer(good);
  CameraModel bad = CameraModel::ideal(0, 10, 1.0);
  EXPECT_THROW((void)renderer.render_linear(bad, Pose::Identity(), std::nullopt, {}), InputError);
  RenderCamera camera;
  camera.imperfections.gamma = {1, -1, 1};
  EXPECT_THROW((void)renderer.render(camera, std::nullopt, {}), InputError);
}

}  // namespace
}  // namespace evg::sim

// The renderer against analytic scenes: plane depth, box silhouettes and ids, distortion,
// shadows, and the projector's light and its occlusion.
#include <gtest/gtest.h>

#include "evg/core/error.hpp"
#include "evg/sim/projector.hpp"
#include "evg/sim/render.hpp"
#include "render_test_world.hpp"

namespace evg::sim {
namespace {

using test::box_mesh;
using test::look_at;
using test::paint;
using test::quad_mesh;
using test::ray_box;
using test::ray_box_certain;

CameraModel distorted_camera(int w, int h, double f) {
  CameraModel m = CameraModel::ideal(w, h, 1.0);
  m.fx = m.fy = f;
  m.cx += 3.3;
  m.cy -= 2.1;
  m.k1 = 0.08;
  m.k2 = 0.01;
  return m;
}

TEST(RenderAnalytic, FrontoParallelPlaneHasItsDistanceAsDepthEverywhere) {
  World world;
  world.materials = {paint("wall", {0.5, 0.5, 0.5})};
  world.meshes = {quad_mesh({0, 0, 3}, {20, 0, 0}, {0, 20, 0}, 0, "wall")};
  const Renderer renderer(world);
  const CameraModel model = distorted_camera(64, 48, 50);
  const LinearImages out = renderer.render_linear(model, Pose::Identity(), std::nullopt, {});
  EXPECT_TRUE(out.textured.empty());
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      ASSERT_NEAR(out.depth.at(x, y), 3.0f, 2e-5f) << x << "," << y;
      ASSERT_EQ(out.material.at(x, y), 0);
    }
}

// Two boxes of one material that are two objects, and one object made of two meshes of two
// materials: the instance image follows the object, the material image the material.
TEST(RenderAnalytic, InstanceIdsNameTheObjectNotTheMaterial) {
  World world;
  world.materials = {paint("grey", {0.5, 0.5, 0.5}), paint("red", {0.8, 0.2, 0.2})};
  const Vec3 lo_a(-0.9, -0.3, 2.0), hi_a(-0.3, 0.3, 2.4), lo_b(0.3, -0.3, 2.0), hi_b(0.9, 0.3, 2.4);
  const Vec3 lo_c(-0.3, 0.4, 2.0), hi_c(0.3, 0.8, 2.4);
  world.objects = {"left", "right"};
  world.meshes = {box_mesh(lo_a, hi_a, 0, "left"), box_mesh(lo_b, hi_b, 0, "right/base"),
                  box_mesh(lo_c, hi_c, 1, "right/top")};
  world.meshes[0].object = 0;
  world.meshes[1].object = 1;
  world.meshes[2].object = 1;
  const Renderer renderer(world);
  const CameraModel model = distorted_camera(80, 60, 40);
  const LinearImages out = renderer.render_linear(model, Pose::Identity(), std::nullopt, {});
  int seen[3] = {0, 0, 0};
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) {
      const Vec3 d = model.ray(Vec2(x, y));
      const int ha = ray_box_certain(Vec3::Zero(), d, lo_a, hi_a, 1e-4);
      const int hb = ray_box_certain(Vec3::Zero(), d, lo_b, hi_b, 1e-4);
      const int hc = ray_box_certain(Vec3::Zero(), d, lo_c, hi_c, 1e-4);
      if (ha == 0 || hb == 0 || hc == 0) continue;  // too close to an edge to call
      const int mesh = ha > 0 ? 0 : hb > 0 ? 1 : hc > 0 ? 2 : -1;
      const int instance = mesh < 0 ? 0 : world.meshes[std::size_t(mesh)].object + 1;
      ASSERT_EQ(out.instance.at(x, y), instance) << x << "," << y;
      ASSERT_EQ(out.material.at(x, y), mesh < 0 ? 255 : world.meshes[std::size_t(mesh)].material)
          << x << "," << y;
      ++seen[instance];
    }
  EXPECT_GT(seen[0], 100);  // background
  EXPECT_GT(seen[1], 100);  // left
  EXPECT_GT(seen[2], 100);  // right, its two meshes
}

// A mesh that names no object (a world built by hand) reads 0, as a miss does; an index past
// the objects is refused when the renderer is built.
TEST(RenderAnalytic, MeshesWithoutAnObjectReadZeroAndBadObjectIndicesAreRefused) {
  World world;
  world.materials = {paint("wall", {0.5, 0.5, 0.5})};
  world.meshes = {quad_mesh({0, 0, 3}, {20, 0, 0}, {0, 20, 0}, 0, "wall")};
  {
    const Renderer renderer(world);
    const LinearImages out =
        renderer.render_linear(distorted_camera(16, 12, 20), Pose::Identity(), std::nullopt, {});
    for (std::uint16_t v : out.instance.data) ASSERT_EQ(v, 0);
  }
  world.meshes[0].object = 0;  // no objects listed
  try {
    const Renderer renderer(world);
    FAIL() << "an object index past World::objects was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("meshes[0] (wall).object"), std::string::npos) << e.what();
  }
}

TEST(RenderAnalytic, BoxSilhouettesAndMaterialIdsWhereTheRaysSay) {
  World world;
  world.materials = {paint("floor", {0.3, 0.3, 0.3}), paint("a", {0.8, 0.2, 0.2}),
                     paint("b", {0.2, 0.8, 0.2})};
  const Vec3 lo_a(-0.5, -0.3, 2.0), hi_a(0.2, 0.4, 2.5), lo_b(0.0, -0.6, 3.0), hi_b(1.0, 0.1, 3.6);
  world.meshes = {box_mesh(lo_a, hi_a, 1, "a"), box_mesh(lo_b, hi_b, 2, "b")};
  const Renderer renderer(world);
  const CameraModel model = distorted_camera(80, 60, 60);
  const LinearImages out = renderer.render_linear(model, Pose::Identity(), std::nullopt, {});
  int checked = 0, a_pixels = 0, b_pixels = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) {
      const Vec3 d = model.ray(Vec2(x, y));
      const int ha = ray_box_certain(Vec3::Zero(), d, lo_a, hi_a, 1e-4);
      const int hb = ray_box_certain(Vec3::Zero(), d, lo_b, hi_b, 1e-4);
      if (ha == 0 || hb == 0) continue;
      ++checked;
      const int expected = ha > 0 ? 1 : hb > 0 ? 2 : 255;  // a is in front of b
      ASSERT_EQ(out.material.at(x, y), expected) << x << "," << y;
      if (expected == 255) {
        EXPECT_EQ(out.depth.at(x, y), 0.0f);
        continue;
      }
      const double t =
          *ray_box(Vec3::Zero(), d, expected == 1 ? lo_a : lo_b, expected == 1 ? hi_a : hi_b);
      EXPECT_NEAR(out.depth.at(x, y), t * d.z(), 1e-4);
      (expected == 1 ? a_pixels : b_pixels)++;
    }
  EXPECT_GT(checked, 80 * 60 * 9 / 10);
  EXPECT_GT(a_pixels, 200);
  EXPECT_GT(b_pixels, 100);
}

TEST(RenderAnalytic, ImagesCarryTheTrueDistortionAndPrincipalPoint) {
  World world;
  world.materials = {paint("marker", {1, 1, 1})};
  const Vec3 centre(0.9, 0.6, 2.0);
  world.meshes = {quad_mesh(centre, {0.04, 0, 0}, {0, 0.04, 0}, 0, "marker")};
  const Renderer renderer(world);
  auto centroid = [&](const CameraModel& model) {
    const LinearImages out = renderer.render_linear(model, Pose::Identity(), std::nullopt, {});
    Vec2 sum = Vec2::Zero();
    int n = 0;
    for (int y = 0; y < model.height; ++y)
      for (int x = 0; x < model.width; ++x)
        if (out.material.at(x, y) == 0) sum += Vec2(x, y), ++n;
    EXPECT_GT(n, 50);
    return Vec2(sum / std::max(n, 1));
  };
  CameraModel model = distorted_camera(320, 240, 250);
  model.k1 = 0.1, model.k2 = 0.0;
  const Vec2 seen = centroid(model);
  EXPECT_LT((seen - *model.project(centre)).norm(), 0.25);
  const Vec2 ideal = centroid(model.undistorted());
  EXPECT_GT((seen - ideal).norm(), 2.0);  // distortion moved it by pixels
}

// Floor, a ceiling light and a blocker box; the camera looks down at the floor.
struct FloorScene {
  World world;
  Vec3 lo{-0.3, -0.3, 1.0}, hi{0.3, 0.3, 1.1};  // blocker
  Vec3 albedo{0.6, 0.5, 0.4};
  Pose T_world_camera = look_at({-2.5, 0.3, 1.6}, {0, 0, 0});
  CameraModel model = CameraModel::ideal(96, 72, 1.2);
  FloorScene() {
    world.materials = {paint("floor", albedo), paint("blocker", {0.9, 0.9, 0.9})};
    world.meshes = {quad_mesh({0, 0, 0}, {3, 0, 0}, {0, 3, 0}, 0, "floor"),
                    box_mesh(lo, hi, 1, "blocker")};
    Light light;
    light.position = {0, 0, 2.5};
    light.intensity = 4.0;
    world.lights = {light};
    world.ambient = 0.15;
  }
  // World point seen at a pixel, from the depth image.
  Vec3 point(const LinearImages& out, int x, int y) const {
    const Vec3 d = model.ray(Vec2(x, y));
    return T_world_camera * Vec3(d * (out.depth.at(x, y) / d.z()));
  }
};

TEST(RenderAnalytic, BlockerCastsItsShadowAndLightFollowsCosOverR2) {
  const FloorScene s;
  const Renderer renderer(s.world);
  const LinearImages out = renderer.render_linear(s.model, s.T_world_camera, std::nullopt, {});
  const Vec3 light = s.world.lights[0].position;
  int shadowed = 0, lit = 0;
  for (int y = 0; y < s.model.height; ++y)
    for (int x = 0; x < s.model.width; ++x) {
      if (out.material.at(x, y) != 0) continue;
      const Vec3 p = s.point(out, x, y);
      const int blocked = ray_box_certain(p, light - p, s.lo, s.hi, 2e-3, 1.0);
      if (blocked == 0) continue;
      const Vec3 to_light = light - p;
      const double r2 = to_light.squaredNorm();
      const double irradiance = blocked > 0 ? 0.0 : 4.0 * to_light.z() / std::sqrt(r2) / r2;
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(out.plain.at(x, y, c), s.albedo[c] * (0.15 + irradiance), 1e-4)
            << x << "," << y << " blocked " << blocked;
      (blocked > 0 ? shadowed : lit)++;
    }
  EXPECT_GT(shadowed, 40);
  EXPECT_GT(lit, 1000);
}

TEST(RenderAnalytic, ProjectorLightIsPatternedAbsentFromPlainAndOccluded) {
  FloorScene s;
  // A second blocker between the projector and the floor, in the camera's view.
  const Vec3 lo(-1.65, -0.6, 0.4), hi(-1.35, -0.3, 0.6);
  s.world.meshes.push_back(box_mesh(lo, hi, 1, "projector blocker"));
  const Renderer renderer(s.world);
  ProjectorParams params;
  params.pattern_px = 512;
  const Pose T_world_projector = look_at({-2.5, -0.8, 1.0}, {0, 0, 0});
  const LinearImages with =
      renderer.render_linear(s.model, s.T_world_camera, T_world_projector, params);
  const LinearImages without =
      renderer.render_linear(s.model, s.T_world_camera, std::nullopt, params);
  EXPECT_EQ(with.plain.data, without.plain.data);  // regular light only, same primary hits
  const ProjectorPattern pattern(params);
  const Vec3 c = T_world_projector.translation();
  int dark = 0, patterned = 0;
  for (int y = 0; y < s.model.height; ++y)
    for (int x = 0; x < s.model.width; ++x) {
      if (with.material.at(x, y) != 0) continue;
      const Vec3 p = s.point(with, x, y);
      const int blocked = std::max(ray_box_certain(p, c - p, lo, hi, 2e-3, 1.0),
                                   ray_box_certain(p, c - p, s.lo, s.hi, 2e-3, 1.0));
      if (blocked == 0) continue;
      const Vec3 to_projector = c - p;
      const double r2 = to_projector.squaredNorm();
      const double seen = pattern.sample((T_world_projector.inverse() * p).cast<float>());
      const double irradiance =
          blocked > 0 ? 0.0 : params.intensity * seen * to_projector.z() / std::sqrt(r2) / r2;
      for (int ch = 0; ch < 3; ++ch)
        ASSERT_NEAR(with.textured.at(x, y, ch) - with.plain.at(x, y, ch), s.albedo[ch] * irradiance,
                    2e-4)
            << x << "," << y << " blocked " << blocked;
      if (blocked > 0) ++dark;
      if (blocked < 0 && seen > 0) ++patterned;
    }
  EXPECT_GT(dark, 30);
  EXPECT_GT(patterned, 1000);
}

}  // namespace
}  // namespace evg::sim

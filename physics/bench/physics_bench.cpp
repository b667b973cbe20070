// bench_physics: settling a generated world's clutter and checking a robot path of 100 stops
// (docs/performance.md, docs/physics.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "evg/physics/robot_path.hpp"
#include "evg/physics/settle.hpp"
#include "physics_scenes.hpp"

namespace {

using evg::Pose;
using evg::Vec3;
using evg::physics::Body;
using evg::physics::ConvexPart;
using evg::physics::StaticMesh;
using evg::physics::testing::box_mesh;

/// A 6 m x 6 m room: floor slab (top z = 0) and four walls 2.5 m high.
std::vector<StaticMesh> room() {
  return {box_mesh("floor", Vec3(-3.5, -3.5, -0.1), Vec3(3.5, 3.5, 0)),
          box_mesh("wall_s", Vec3(-3.1, -3.1, 0), Vec3(3.1, -3, 2.5)),
          box_mesh("wall_n", Vec3(-3.1, 3, 0), Vec3(3.1, 3.1, 2.5)),
          box_mesh("wall_w", Vec3(-3.1, -3, 0), Vec3(-3, 3, 2.5)),
          box_mesh("wall_e", Vec3(3, -3, 0), Vec3(3.1, 3, 2.5))};
}

ConvexPart box_part(const Vec3& half, const Vec3& at) {
  ConvexPart p;
  p.half_extents = half;
  p.T_body_part = evg::make_pose(at, 0.0);
  return p;
}

/// 30 bodies as a generated world holds them, on spots 1 m apart: per six, three boxes (the
/// second dropped onto the first), a bin (cylinder), a model's 64-point hull and a chair of six
/// boxes.
std::vector<Body> clutter() {
  std::vector<Eigen::Vector3f> blob;
  for (int i = 0; i < 400; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / 400, r = std::sqrt(1 - z * z), a = 2.39996 * i;
    blob.emplace_back(float(0.18 * r * std::cos(a)), float(0.12 * r * std::sin(a)),
                      float(0.15 * z * (1 + 0.1 * std::sin(5 * a))));
  }
  const ConvexPart hull = evg::physics::hull_part(blob, 64);
  std::vector<Body> bodies;
  for (int i = 0; i < 30; ++i) {
    Body b;
    b.name = "clutter_" + std::to_string(i);
    const int spot_index = i % 6 == 1 ? i - 1 : i;  // the second box lands on the first
    const Vec3 spot(-2.4 + 1.0 * (spot_index % 5), -2.5 + 1.0 * (spot_index / 5), 0.0);
    const double yaw = 0.37 * i, tilt = 0.15 * (i % 4);
    switch (i % 6) {
      case 0:
      case 1:
      case 3:
        b.parts.push_back(box_part(Vec3(0.2, 0.15, 0.12), Vec3::Zero()));
        b.mass_kg = 1.5;
        b.T_world_body =
            evg::make_pose(spot + Vec3(0.03, 0.02, i % 6 == 1 ? 0.55 : 0.2), yaw, tilt);
        break;
      case 2: {
        ConvexPart c;
        c.kind = ConvexPart::Kind::kCylinder;
        c.radius_m = 0.15;
        c.height_m = 0.4;
        b.parts.push_back(c);
        b.mass_kg = 2.0;
        b.T_world_body = evg::make_pose(spot + Vec3(0, 0, 0.35), yaw, tilt);
        break;
      }
      case 4:
        b.parts.push_back(hull);
        b.mass_kg = 3.0;
        b.T_world_body = evg::make_pose(spot + Vec3(0, 0, 0.3), yaw, tilt, 0.2);
        break;
      default:  // chair: seat, four legs, back; body frame at its feet
        b.mass_kg = 4.0;
        b.parts.push_back(box_part(Vec3(0.2, 0.2, 0.02), Vec3(0, 0, 0.45)));
        for (double x : {-0.17, 0.17})
          for (double y : {-0.17, 0.17})
            b.parts.push_back(box_part(Vec3(0.02, 0.02, 0.215), Vec3(x, y, 0.215)));
        b.parts.push_back(box_part(Vec3(0.02, 0.2, 0.2), Vec3(-0.18, 0, 0.67)));
        b.T_world_body = evg::make_pose(spot + Vec3(0, 0, 0.1), yaw);
    }
    bodies.push_back(b);
  }
  return bodies;
}

void BM_SettleClutter(benchmark::State& state) {
  const auto statics = room();
  const auto bodies = clutter();
  evg::physics::SettleResult r;
  for (auto _ : state) {
    r = evg::physics::settle(statics, bodies);
    benchmark::DoNotOptimize(r);
  }
  state.counters["bodies"] = double(bodies.size());
  state.counters["steps"] = r.steps;
  state.counters["at_rest"] = r.at_rest;
  state.counters["max_pen_mm"] = 1000 * r.max_penetration_m;
}
BENCHMARK(BM_SettleClutter)->Unit(benchmark::kMillisecond);

/// A leafy mesh of `n` small triangles in a ball (a plant's foliage) centred on `c`.
StaticMesh foliage(const std::string& name, const Vec3& c, int n) {
  StaticMesh m;
  m.name = name;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = 2.39996 * i;
    const Vec3 p = c + 0.4 * Vec3(r * std::cos(a), r * std::sin(a), z);
    const int base = int(m.vertices.size());
    m.vertices.push_back(p.cast<float>());
    m.vertices.push_back((p + Vec3(0.03, 0.0, 0.01)).cast<float>());
    m.vertices.push_back((p + Vec3(0.0, 0.03, 0.02)).cast<float>());
    m.triangles.emplace_back(base, base + 1, base + 2);
  }
  return m;
}

void BM_RobotPath100Stops(benchmark::State& state) {
  // The room with two plants of 20 000 leaves each and four pillars; 100 stops 0.11 m apart on
  // a loop 1.8 m from the room's centre, clear of everything (595 placements of the robot).
  std::vector<StaticMesh> world = room();
  world.push_back(foliage("plant_a", Vec3(-2.4, -2.4, 1.0), 20000));
  world.push_back(foliage("plant_b", Vec3(2.4, 2.4, 1.0), 20000));
  for (int k = 0; k < 4; ++k) {
    const Vec3 c(k % 2 ? 0.6 : -0.6, k / 2 ? 0.6 : -0.6, 0);
    world.push_back(
        box_mesh("pillar_" + std::to_string(k), c - Vec3(0.1, 0.1, 0), c + Vec3(0.1, 0.1, 2.5)));
  }
  std::vector<Vec3> stops;
  for (int s = 0; s < 100; ++s) {
    const double a = 2 * evg::kPi * s / 100;
    stops.emplace_back(1.8 * std::cos(a), 1.8 * std::sin(a), 0.0);
  }
  const evg::physics::RobotBody robot;
  bool clear = false;
  for (auto _ : state) {
    const auto hit = evg::physics::first_path_collision(world, robot, stops);
    clear = !hit.has_value();
    benchmark::DoNotOptimize(clear);
  }
  state.counters["stops"] = double(stops.size());
  state.counters["clear"] = clear;
}
BENCHMARK(BM_RobotPath100Stops)->Unit(benchmark::kMillisecond);

}  // namespace

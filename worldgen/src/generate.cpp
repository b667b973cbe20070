#include "evg/worldgen/generate.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "clutter.hpp"
#include "evg/core/error.hpp"
#include "evg/physics/robot_path.hpp"
#include "evg/physics/settle.hpp"
#include "evg/sim/robot_check.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/traverse.hpp"
#include "scene_writer.hpp"

namespace evg::worldgen {
namespace {

using namespace detail;

constexpr int kMaxAttempts = 40;
constexpr double kMaxExtent = 14.0;
constexpr const char* kAssetFiles[] = {
    "bench.obj",  "bench.mtl",  "bench.png", "bin.ply",
    "poster.obj", "poster.mtl", "poster.png"};  // [m]: keeps the 2 cm grid under ~70 million cells

double path_length(const std::vector<Vec2>& path) {
  double l = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) l += (path[i + 1] - path[i]).norm();
  return l;
}

double ceiling_at(const Layout& layout, const Raster& raster, const Vec2& p) {
  const int z = raster.zone_at(int(std::floor(p.x() / kUnit)), int(std::floor(p.y() / kUnit)));
  return z < 0 ? 2.4 : layout.zones[std::size_t(z)].ceiling_m;
}

/// Two overhead training triplets: behind the start looking along the path, and at the far
/// end (for a loop, the opposite corner) looking on along it.
std::vector<Pose> overhead_poses(const Layout& layout, const Raster& raster, Style style) {
  const auto& p = layout.path;
  const auto triplet = [&](const Vec2& at, const Vec2& towards) {
    const Vec2 d = (towards - at).normalized();
    const double yaw = std::atan2(d.y(), d.x());
    return make_pose(Vec3(at.x(), at.y(), ceiling_at(layout, raster, at) - 0.25), yaw,
                     40.0 * M_PI / 180.0);
  };
  const Vec2 first_dir = (p[1] - p[0]).normalized();
  std::vector<Pose> poses = {triplet(p[0] - 0.3 * first_dir, p[1])};
  if (style == Style::kLoop)
    poses.push_back(triplet(p[2], p[3]));
  else
    poses.push_back(triplet(p.back(), p[p.size() - 2]));
  return poses;
}

std::string write_and_load(const std::string& dir, const std::string& text, sim::Scene* scene) {
  const std::string path = (std::filesystem::path(dir) / "check.scene").string();
  {
    std::ofstream f(path, std::ios::binary);
    f << text;
    if (!f) throw IoError(path, "cannot write the scene being checked");
  }
  *scene = sim::load_scene(path);
  return path;
}

/// The robot's base positions to check: every stop and every corner, in path order.
std::vector<Vec3> robot_positions(const sim::Scene& scene, const std::vector<Vec2>& path) {
  const std::vector<Pose> stops = sim::traverse_stops(scene.traverse, scene.floor_z);
  std::vector<Vec3> out;
  // Merge stops with the waypoints by arc length so that a turn is driven through its corner.
  std::size_t s = 0;
  double walked = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) walked += (path[i] - path[i - 1]).norm();
    while (s < stops.size() && s * scene.traverse.spacing_m < walked - 1e-9) {
      const Vec3 t = stops[s++].translation();
      out.emplace_back(t.x(), t.y(), scene.floor_z);
    }
    out.emplace_back(path[i].x(), path[i].y(), scene.floor_z);
  }
  for (; s < stops.size(); ++s)
    out.emplace_back(stops[s].translation().x(), stops[s].translation().y(), scene.floor_z);
  return out;
}

}  // namespace

Style parse_style(const std::string& name) {
  if (name == "corridor") return Style::kCorridor;
  if (name == "office") return Style::kOffice;
  if (name == "loop") return Style::kLoop;
  throw InputError("generate", 0, "style", "expected corridor, office or loop, got '" + name + "'");
}

const char* style_name(Style style) {
  switch (style) {
    case Style::kCorridor:
      return "corridor";
    case Style::kOffice:
      return "office";
    case Style::kLoop:
      return "loop";
  }
  return "?";
}

void GenerateOptions::validate() const {
  if (!(robot_radius_m > 0.05 && robot_radius_m < 0.6))
    throw InputError("generate", 0, "robot_radius_m", "must be in (0.05, 0.6) m");
  if (!(robot_height_m > 0.6 && robot_height_m < 2.0))
    throw InputError("generate", 0, "robot_height_m", "must be in (0.6, 2.0) m (above the rig)");
  if (max_stops < 2 || max_stops > 1000)
    throw InputError("generate", 0, "max_stops", "must be in [2, 1000]");
}

GeneratedWorld generate_world(const GenerateOptions& options, const std::string& assets_dir,
                              const std::string& work_dir) {
  options.validate();
  // The scenes checked here refer to their models as assets/NAME, as the written one will.
  namespace fs = std::filesystem;
  fs::create_directories(fs::path(work_dir) / "assets");
  for (const char* f : kAssetFiles) {
    const fs::path from = fs::path(assets_dir) / f;
    if (!fs::is_regular_file(from)) throw IoError(from.string(), "asset file not found");
    fs::copy_file(from, fs::path(work_dir) / "assets" / f, fs::copy_options::overwrite_existing);
  }
  const ClutterShapes shapes = load_clutter_shapes(assets_dir);
  physics::RobotBody robot;
  robot.radius_m = options.robot_radius_m;
  robot.height_m = options.robot_height_m;
  Rng top(options.seed ^ (std::uint64_t(options.style) << 56));
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    Rng rng = top.fork(std::uint64_t(attempt) + 1);
    Rng layout_rng = rng.fork(10);
    const Layout layout = make_layout(options.style, layout_rng);
    if (layout.zones.empty() || layout.path.size() < 2) continue;
    const Raster raster(layout);
    if (metres(raster.width()) > kMaxExtent || metres(raster.height()) > kMaxExtent) continue;
    Rng structure_rng = rng.fork(11);
    const Structure structure = make_structure(layout, raster, structure_rng, robot.radius_m);

    GeneratedWorld world;
    world.attempts = attempt + 1;
    world.path_length_m = path_length(layout.path);
    SceneText head;
    head.name =
        std::string("generated_") + style_name(options.style) + "_" + std::to_string(options.seed);
    head.comment = std::string("A generated ") + style_name(options.style) + " world, seed " +
                   std::to_string(options.seed) + " (docs/worlds.md).";
    head.spacing_m =
        std::max(0.3, std::ceil(world.path_length_m / (options.max_stops - 1) / 0.01) * 0.01);
    head.robot_radius_m = robot.radius_m;
    head.robot_height_m = robot.height_m;
    head.overhead = overhead_poses(layout, raster, options.style);

    // The structure alone: the path must pass it, and it is what the clutter falls onto.
    sim::Scene scene;
    const Rng palette = rng.fork(12);
    write_and_load(work_dir, scene_text(head, layout, structure, {}, palette), &scene);
    const std::vector<Vec3> positions = robot_positions(scene, layout.path);
    if (physics::first_path_collision(sim::static_meshes(scene.world), robot, positions)) continue;

    std::vector<ClutterItem> clutter;
    bool checked = true;  // `scene` is the scene of `clutter`, loaded and its path clear
    if (options.clutter) {
      checked = false;
      Rng clutter_rng = rng.fork(13);
      clutter = draw_clutter(layout, raster, structure, clutter_rng, robot.radius_m);
      const std::vector<physics::StaticMesh> statics = sim::static_meshes(scene.world);
      // Settle; a body that comes to rest where the robot drives is taken out, then again.
      for (int round = 0; round < 6; ++round) {
        std::vector<physics::Body> bodies;
        for (const ClutterItem& c : clutter) bodies.push_back(body_of(c, shapes));
        const physics::SettleResult settled = physics::settle(statics, bodies);
        std::vector<ClutterItem> rested = clutter;
        for (std::size_t i = 0; i < rested.size(); ++i)
          rested[i].T_world_body = settled.T_world_body[i];
        world.settle_steps = settled.steps;
        world.max_penetration_m = settled.max_penetration_m;
        write_and_load(work_dir, scene_text(head, layout, structure, rested, palette), &scene);
        const auto hit =
            physics::first_path_collision(sim::static_meshes(scene.world), robot, positions);
        if (!hit) {
          clutter = rested;
          checked = true;
          break;
        }
        const std::string body = hit->object.substr(0, hit->object.find('/'));
        const auto it = std::find_if(clutter.begin(), clutter.end(),
                                     [&](const ClutterItem& c) { return c.name == body; });
        if (it == clutter.end()) throw Error("generate: the path hits '" + hit->object + "'");
        clutter.erase(it);
        ++world.clutter_dropped;
      }
    }
    world.scene_text = scene_text(head, layout, structure, clutter, palette);
    if (!checked) {  // the last round took a body out: check what is left once more
      write_and_load(work_dir, world.scene_text, &scene);
      if (physics::first_path_collision(sim::static_meshes(scene.world), robot, positions))
        continue;  // six rounds did not clear it: draw another layout
    }
    std::filesystem::remove(std::filesystem::path(work_dir) / "check.scene");
    world.zones = int(layout.zones.size());
    world.rooms = layout.rooms;
    for (const WallPiece& w : structure.walls) {
      world.doors += w.feature.kind == WallFeature::Kind::kDoor;
      if (w.feature.kind == WallFeature::Kind::kPoster &&
          std::find(world.asset_files.begin(), world.asset_files.end(), "poster.obj") ==
              world.asset_files.end())
        world.asset_files.insert(world.asset_files.end(),
                                 {"poster.obj", "poster.mtl", "poster.png"});
    }
    world.pillars = int(structure.pillars.size());
    world.lights = int(structure.lights.size());
    world.clutter = int(clutter.size());
    for (const ClutterItem& c : clutter) {
      const auto need = [&](std::initializer_list<const char*> files) {
        for (const char* f : files)
          if (std::find(world.asset_files.begin(), world.asset_files.end(), f) ==
              world.asset_files.end())
            world.asset_files.push_back(f);
      };
      if (c.kind == ClutterItem::Kind::kBin) need({"bin.ply"});
      if (c.kind == ClutterItem::Kind::kBench) need({"bench.obj", "bench.mtl", "bench.png"});
    }
    std::sort(world.asset_files.begin(), world.asset_files.end());
    world.stops = scene.traverse.stops;
    world.extent_m[0] = structure.hi.x() - structure.lo.x();
    world.extent_m[1] = structure.hi.y() - structure.lo.y();
    return world;
  }
  throw Error("generate: no " + std::string(style_name(options.style)) + " layout for seed " +
              std::to_string(options.seed) + " passed the checks in " +
              std::to_string(kMaxAttempts) + " attempts");
}

}  // namespace evg::worldgen

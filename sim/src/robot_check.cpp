// The scene's robot along the planned stops: a traverse that collides is refused.
#include "evg/sim/robot_check.hpp"

#include <cstdio>

#include "evg/core/error.hpp"
#include "evg/physics/robot_path.hpp"

namespace evg::sim {
namespace {

std::string stop_text(int index, const Vec3& base) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "stop %d (%.2f, %.2f)", index, base.x(), base.y());
  return buf;
}

}  // namespace

std::vector<physics::StaticMesh> static_meshes(const World& world) {
  std::vector<physics::StaticMesh> statics;
  statics.reserve(world.meshes.size());
  for (const Mesh& m : world.meshes) statics.push_back({m.name, m.vertices, m.triangles});
  return statics;
}

std::vector<Vec3> robot_stops(const std::vector<PlannedView>& views, double floor_z) {
  std::vector<Vec3> stops;
  for (const PlannedView& v : views) {
    if (v.kind != io::ViewKind::kGround || v.stop < 0) continue;
    if (std::size_t(v.stop) >= stops.size()) stops.resize(std::size_t(v.stop) + 1, Vec3::Zero());
    const Vec3 rig = v.T_world_rig.translation();
    stops[std::size_t(v.stop)] = Vec3(rig.x(), rig.y(), floor_z);
  }
  return stops;
}

void check_robot_traverse(const Scene& scene, const std::vector<PlannedView>& views) {
  if (!scene.robot) return;
  const std::vector<Vec3> stops = robot_stops(views, scene.floor_z);
  const auto hit = physics::first_path_collision(static_meshes(scene.world), *scene.robot, stops);
  if (!hit) return;
  const std::string where =
      hit->to_stop < 0 ? "at " + stop_text(hit->stop, stops[std::size_t(hit->stop)])
                       : "between " + stop_text(hit->stop, stops[std::size_t(hit->stop)]) +
                             " and " + stop_text(hit->to_stop, stops[std::size_t(hit->to_stop)]);
  char depth[160];
  std::snprintf(depth, sizeof depth, " at (%.2f, %.2f, %.2f), %.1f cm deep, ", hit->point_world.x(),
                hit->point_world.y(), hit->point_world.z(), 100 * hit->depth_m);
  char size[96];
  std::snprintf(size, sizeof size, "the robot (radius %.3g m, height %.3g m) hits '",
                scene.robot->radius_m, scene.robot->height_m);
  throw InputError(scene.path, 0, "robot",
                   size + hit->object + "'" + depth + where + " of the traverse");
}

}  // namespace evg::sim

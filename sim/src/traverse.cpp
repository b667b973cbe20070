#include "evg/sim/traverse.hpp"

#include <cmath>
#include <cstdio>

namespace evg::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586;

/// Yaw of a rotation's forward (x) axis seen from above [rad].
double yaw_of(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

std::string view_id(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "v%03zu", index);
  return buf;
}

std::vector<PlannedView> plan_views(const TraverseParams& t, double floor_z,
                                    const std::vector<Pose>& T_world_rig_overhead) {
  t.validate();
  const Vec3 along(std::cos(t.direction_rad), std::sin(t.direction_rad), 0.0);
  const Vec3 first(t.start.x(), t.start.y(), floor_z + t.rig_height_m);
  std::vector<PlannedView> views;
  views.reserve(std::size_t(t.stops) * t.headings + T_world_rig_overhead.size());
  for (int s = 0; s < t.stops; ++s) {
    const Vec3 position = first + along * (s * t.spacing_m);
    for (int h = 0; h < t.headings; ++h) {
      PlannedView v;
      v.id = view_id(views.size());
      v.stop = s;
      v.heading_rad = std::remainder(t.direction_rad + kTwoPi * h / t.headings, kTwoPi);
      v.T_world_rig = make_pose(position, v.heading_rad);
      views.push_back(v);
    }
  }
  for (const Pose& T_world_rig : T_world_rig_overhead) {
    PlannedView v;
    v.id = view_id(views.size());
    v.kind = io::ViewKind::kOverhead;
    v.heading_rad = yaw_of(T_world_rig.linear());
    v.T_world_rig = T_world_rig;
    views.push_back(v);
  }
  return views;
}

}  // namespace evg::sim

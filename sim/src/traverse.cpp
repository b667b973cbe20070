#include "evg/sim/traverse.hpp"

#include <Eigen/Geometry>
#include <algorithm>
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

std::vector<PathStop> stops_along(const std::vector<Vec2>& waypoints, double spacing_m) {
  std::vector<PathStop> stops;
  if (waypoints.size() < 2 || !(spacing_m > 0.0)) return stops;
  // Arc length of each stop: k * spacing; the tolerance keeps a stop that lands on the end.
  double segment_start = 0.0, next = 0.0;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Vec2 d = waypoints[i + 1] - waypoints[i];
    const double length = d.norm();
    const bool last = i + 2 == waypoints.size();
    const double end = segment_start + length;
    const double yaw = std::atan2(d.y(), d.x());
    while (next < end - 1e-9 || (last && next <= end + 1e-9)) {
      const double t = std::min(1.0, (next - segment_start) / length);
      stops.push_back({waypoints[i] + t * d, yaw});
      next = spacing_m * double(stops.size());
    }
    segment_start = end;
  }
  return stops;
}

namespace {

/// A stop's first heading: its pose and, for the yaw-only kinds, the yaw it was made from
/// (kept exact: recovering it from the rotation would not round-trip bit for bit).
struct Stop {
  Pose T_world_rig;
  double yaw_rad;
};

std::vector<Stop> plan_stops(const TraverseParams& t, double floor_z) {
  t.validate();
  std::vector<Stop> stops;
  stops.reserve(std::size_t(t.stops));
  const double z = floor_z + t.rig_height_m;
  switch (t.kind) {
    case TraverseParams::Kind::kLine: {
      const Vec3 along(std::cos(t.direction_rad), std::sin(t.direction_rad), 0.0);
      const Vec3 first(t.start.x(), t.start.y(), z);
      for (int s = 0; s < t.stops; ++s)
        stops.push_back(
            {make_pose(first + along * (s * t.spacing_m), t.direction_rad), t.direction_rad});
      break;
    }
    case TraverseParams::Kind::kWaypoints: {
      const std::vector<PathStop> path = stops_along(t.waypoints, t.spacing_m);
      for (int s = 0; s < t.stops && s < int(path.size()); ++s) {
        const double yaw =
            t.facing == TraverseParams::Facing::kPath ? path[s].yaw_rad : t.direction_rad;
        stops.push_back({make_pose(Vec3(path[s].position.x(), path[s].position.y(), z), yaw), yaw});
      }
      break;
    }
    case TraverseParams::Kind::kPoses:
      for (int s = 0; s < t.stops; ++s) stops.push_back({t.poses[s], yaw_of(t.poses[s].linear())});
      break;
  }
  return stops;
}

}  // namespace

std::vector<Pose> traverse_stops(const TraverseParams& t, double floor_z) {
  std::vector<Pose> poses;
  for (const Stop& s : plan_stops(t, floor_z)) poses.push_back(s.T_world_rig);
  return poses;
}

std::vector<PlannedView> plan_views(const TraverseParams& t, double floor_z,
                                    const std::vector<Pose>& T_world_rig_overhead) {
  const std::vector<Stop> stops = plan_stops(t, floor_z);
  std::vector<PlannedView> views;
  views.reserve(stops.size() * t.headings + T_world_rig_overhead.size());
  for (std::size_t s = 0; s < stops.size(); ++s) {
    const double first_yaw = stops[s].yaw_rad;
    for (int h = 0; h < t.headings; ++h) {
      PlannedView v;
      v.id = view_id(views.size());
      v.stop = int(s);
      v.heading_rad = std::remainder(first_yaw + kTwoPi * h / t.headings, kTwoPi);
      if (t.kind != TraverseParams::Kind::kPoses) {
        v.T_world_rig = make_pose(stops[s].T_world_rig.translation(), v.heading_rad);
      } else {  // a pose as the file gives it; each further heading turns it about the vertical
        v.T_world_rig = stops[s].T_world_rig;
        if (h > 0)
          v.T_world_rig.linear() =
              Eigen::AngleAxisd(kTwoPi * h / t.headings, Vec3::UnitZ()).toRotationMatrix() *
              stops[s].T_world_rig.linear();
      }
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

void add_training_views(std::vector<PlannedView>& views) {
  std::vector<PlannedView> training;
  int last_stop = -1;
  for (const PlannedView& v : views) {
    if (v.kind != io::ViewKind::kGround || v.stop == last_stop) continue;
    last_stop = v.stop;
    PlannedView t = v;
    t.kind = io::ViewKind::kTraining;
    training.push_back(t);
  }
  for (PlannedView& t : training) {
    t.id = view_id(views.size());
    views.push_back(t);
  }
}

}  // namespace evg::sim

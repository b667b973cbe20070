#include "scene_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace evg::worldgen::detail {
namespace {

using Kind = ClutterItem::Kind;

std::string vec(std::initializer_list<double> v, int decimals = 4) {
  std::string s = "[";
  for (const double x : v) s += (s.size() > 1 ? ", " : "") + number(x, decimals);
  return s + "]";
}

std::string colour(const Vec3& c) { return vec({c.x(), c.y(), c.z()}, 3); }

/// Yaw, pitch and roll [deg] of R = Rz(yaw) Ry(pitch) Rx(roll), as make_pose() builds it.
Vec3 ypr_deg(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return Vec3(std::atan2(R(1, 0), R(0, 0)), pitch, std::atan2(R(2, 1), R(2, 2))) * 180.0 / M_PI;
}

/// position, base_m and the three angles of a settled body frame.
std::string placement(const Pose& T) {
  const Vec3 t = T.translation(), a = ypr_deg(T.linear());
  return "position: " + vec({t.x(), t.y()}) + ", base_m: " + number(t.z()) +
         ", yaw_deg: " + number(a.x(), 3) + ", pitch_deg: " + number(a.y(), 3) +
         ", roll_deg: " + number(a.z(), 3);
}

/// A pale paint colour: stereo's blank-wall case.
Vec3 paint(Rng& rng) {
  const Vec3 tint(rng.uniform(0.9, 1.0), rng.uniform(0.88, 1.0), rng.uniform(0.8, 0.98));
  return tint * rng.uniform(0.65, 0.85);
}

const char* const kFinishes[] = {"wall_paint_a", "wall_paint_b", "wall_paint_c", "wood_panel"};

}  // namespace

std::string number(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string scene_text(const SceneText& head, const Layout& layout, const Structure& st,
                       const std::vector<ClutterItem>& clutter, Rng palette) {
  std::ostringstream o;
  std::istringstream comment(head.comment);
  for (std::string line; std::getline(comment, line);) o << "# " << line << "\n";
  o << "# Units: metres and degrees. World z up, floor at z = 0. Written by evgrid generate.\n";
  o << "name: " << head.name << "\nfloor_z: 0.0\nambient: 0.15\nbackground: [0.0, 0.0, 0.0]\n\n";

  // The grid: 2 cm cells over the floor plan, from just under the floor to over the ceiling
  // slabs; every edge a multiple of 4 cells so the quick configuration's 8 cm cells fit.
  const auto cells = [](double extent) { return 4 * int(std::ceil(extent / 0.02 / 4 - 1e-9)); };
  o << "grid: {dims: [" << cells(st.hi.x() - st.lo.x()) << ", " << cells(st.hi.y() - st.lo.y())
    << ", " << cells(st.top_m + 0.08) << "], cell_size_m: 0.02, origin: "
    << vec({st.lo.x(), st.lo.y(), -0.04}) << "}\n\n";
  o << "rig: {baseline_m: 0.12, width: 640, height: 480, hfov_deg: 65, pitch_deg: 0}\n"
    << "projector: {enabled: true, position: [0.0, 0.0, -0.08], hfov_deg: 80, vfov_deg: 65, "
       "intensity: 3.0, pattern_px: 1024, blob_px: 2.0, seed: 7}\n\n";
  o << "traverse:\n  waypoints: [";
  for (std::size_t i = 0; i < layout.path.size(); ++i)
    o << (i ? ", " : "") << vec({layout.path[i].x(), layout.path[i].y()});
  o << "]\n  spacing_m: " << number(head.spacing_m) << "\n  headings: " << head.headings
    << "\n  facing: path\n  rig_height_m: 0.5\n";
  o << "robot: {radius_m: " << number(head.robot_radius_m)
    << ", height_m: " << number(head.robot_height_m) << "}\n\n";
  o << "overhead:\n";
  for (const Pose& T : head.overhead) {
    const Vec3 t = T.translation(), a = ypr_deg(T.linear());
    o << "  - {position: " << vec({t.x(), t.y(), t.z()}) << ", yaw_deg: " << number(a.x(), 3)
      << ", pitch_deg: " << number(a.y(), 3) << "}\n";
  }
  o << "\nimperfections: {distortion: true, k1_max: 0.08, principal_offset: true, "
       "principal_offset_px: 4.0, misalignment: true, misalignment_deg: 0.23, gamma: true, "
       "gamma_spread: 0.25, noise: true, noise_sigma: 1.5, blur: true, blur_px: 0.6, "
       "calibration_residual_px: 2.0}\n\n";

  // Materials: the cases stereo finds hard (blank paint, low-contrast wood, fine carpet);
  // image textures come with the model files (poster, bench).
  Rng p = palette.fork(3);
  o << "materials:\n";
  for (int i = 0; i < 3; ++i)
    o << "  - {name: " << kFinishes[i] << ", pattern: paint, colour: " << colour(paint(p)) << "}\n";
  const double wood = p.uniform(0.8, 1.1);
  o << "  - {name: wood_panel, pattern: wood, colour: " << colour(Vec3(0.45, 0.32, 0.2) * wood)
    << ", colour2: " << colour(Vec3(0.6, 0.45, 0.3) * wood)
    << ", scale_m: 0.008, contrast: " << number(p.uniform(0.15, 0.35), 2) << ", grain_axis: [0, 0, 1]}\n";
  const Vec3 carpet(p.uniform(0.15, 0.3), p.uniform(0.15, 0.3), p.uniform(0.15, 0.35));
  o << "  - {name: carpet, pattern: carpet, colour: " << colour(carpet)
    << ", colour2: " << colour(carpet * 2.2) << ", scale_m: 0.004}\n";
  o << "  - {name: ceiling_paint, pattern: paint, colour: [0.9, 0.9, 0.9]}\n"
       "  - {name: door_wood, pattern: wood, colour: [0.42, 0.28, 0.16], colour2: [0.62, 0.44, "
       "0.27], scale_m: 0.008, contrast: 0.35}\n"
       "  - {name: pillar_paint, pattern: paint, colour: "
    << colour(paint(p) * 0.85) << "}\n"
    << "  - {name: cardboard, pattern: carpet, colour: [0.45, 0.34, 0.22], colour2: [0.6, 0.48, "
       "0.32], scale_m: 0.02, contrast: 0.5}\n"
       "  - {name: chair_wood, pattern: wood, colour: [0.5, 0.33, 0.18], colour2: [0.66, 0.47, "
       "0.28], scale_m: 0.006, contrast: 0.5, grain_axis: [1, 0, 0]}\n"
       "  - {name: terracotta, pattern: paint, colour: [0.55, 0.3, 0.2]}\n"
       "  - {name: leaf, pattern: leaf, colour: [0.08, 0.3, 0.07], colour2: [0.25, 0.52, 0.15], "
       "scale_m: 0.01, underside: 0.35}\n"
       "  - {name: stem, pattern: paint, colour: [0.3, 0.24, 0.12]}\n"
       "  - {name: bin_blue, pattern: paint, colour: [0.15, 0.25, 0.45]}\n\n";

  o << "lights:\n";
  for (const Vec3& l : st.lights)
    o << "  - {position: " << vec({l.x(), l.y(), l.z()}, 3)
      << ", colour: [1.0, 0.96, 0.88], intensity: 4.0}\n";

  o << "\nobjects:\n";
  o << "  - {type: floor, name: floor, material: carpet, min: " << vec({st.lo.x(), st.lo.y()})
    << ", max: " << vec({st.hi.x(), st.hi.y()}) << ", thickness_m: 0.04}\n";
  for (std::size_t i = 0; i < st.ceilings.size(); ++i) {
    const CeilingPiece& c = st.ceilings[i];
    o << "  - {type: ceiling, name: ceiling_" << i << ", material: ceiling_paint, min: "
      << vec({c.lo.x(), c.lo.y()}) << ", max: " << vec({c.hi.x(), c.hi.y()})
      << ", height_m: " << number(c.height_m) << ", thickness_m: " << number(st.top_m - c.height_m)
      << "}\n";
  }
  for (std::size_t i = 0; i < st.walls.size(); ++i) {
    const WallPiece& w = st.walls[i];
    o << "  - {type: wall, name: wall_" << i << ", material: " << kFinishes[w.finish]
      << ", points: [" << vec({w.a.x(), w.a.y()}) << ", " << vec({w.b.x(), w.b.y()})
      << "], thickness_m: " << number(w.thickness_m) << ", height_m: " << number(st.top_m) << "}\n";
  }
  int doors = 0, posters = 0;
  for (std::size_t i = 0; i < st.walls.size(); ++i) {
    const WallFeature& f = st.walls[i].feature;
    if (f.kind == WallFeature::Kind::kDoor)
      o << "  - {type: door, name: door_" << doors++ << ", material: door_wood, wall: wall_" << i
        << ", segment: 0, at_m: " << number(f.at_m) << ", side: " << (f.left ? "left" : "right")
        << "}\n";
    if (f.kind == WallFeature::Kind::kPoster)
      o << "  - {type: mesh, name: poster_" << posters++ << ", file: assets/poster.obj, position: "
        << vec({f.position.x(), f.position.y()}) << ", base_m: " << number(f.base_m)
        << ", yaw_deg: " << number(f.yaw_deg, 3) << "}\n";
  }
  for (std::size_t i = 0; i < st.pillars.size(); ++i) {
    const Pillar& p = st.pillars[i];
    o << "  - {type: pillar, name: pillar_" << i << ", material: pillar_paint, position: "
      << vec({p.position.x(), p.position.y()});
    if (p.sides == 4)
      o << ", size: " << vec({p.radius_m * std::sqrt(2.0), p.radius_m * std::sqrt(2.0)});
    else
      o << ", sides: " << p.sides << ", radius_m: " << number(p.radius_m);
    o << ", height_m: " << number(p.height_m) << "}\n";
  }
  for (const ClutterItem& c : clutter) {
    o << "  - {type: ";
    switch (c.kind) {
      case Kind::kBox:
        o << "box, name: " << c.name << ", material: cardboard, size: "
          << vec({c.size.x(), c.size.y(), c.size.z()}) << ", " << placement(c.T_world_body);
        break;
      case Kind::kChair:
        o << "chair, name: " << c.name << ", material: chair_wood, " << placement(c.T_world_body);
        break;
      case Kind::kBin:
        o << "mesh, name: " << c.name << ", file: assets/bin.ply, material: bin_blue, "
          << placement(c.T_world_body);
        break;
      case Kind::kBench:
        o << "mesh, name: " << c.name << ", file: assets/bench.obj, " << placement(c.T_world_body);
        break;
      case Kind::kPlant: {
        // A plant's pot stands upright (the scene keeps no tilt for plants).
        const Vec3 t = c.T_world_body.translation();
        o << "plant, name: " << c.name << ", position: " << vec({t.x(), t.y()})
          << ", base_m: " << number(t.z()) << ", pot_material: terracotta, leaf_material: leaf, "
          << "stem_material: stem, height_m: " << number(c.plant_height_m)
          << ", seed: " << c.plant_seed;
        break;
      }
    }
    o << "}\n";
  }
  return o.str();
}

}  // namespace evg::worldgen::detail

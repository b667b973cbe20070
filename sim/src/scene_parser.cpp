// The scene file's top level and its run parameters (grid, rig, projector, traverse,
// overhead cameras, imperfections). Geometry and materials: scene_parse_world.cpp,
// scene_objects.cpp.
#include <filesystem>
#include <fstream>
#include <initializer_list>

#include "evg/core/error.hpp"
#include "evg/io/trajectory_io.hpp"
#include "evg/sim/scene.hpp"
#include "scene_parse.hpp"

namespace evg::sim {
namespace detail {

void relocate(const InputError& error, const MapReader& section) {
  const std::string& key = error.key();
  std::string file_key = key;
  for (const char* suffix : {"", "_m", "_deg", "_px", "_rad"})
    if (section.has(key + suffix)) file_key = key + suffix;
  // The message without the "file: 'key': " prefix the error added.
  const std::string what = error.what(), marker = "'" + key + "': ";
  const auto at = what.find(marker);
  const std::string message = at == std::string::npos ? what : what.substr(at + marker.size());
  throw InputError(section.file().path, section.line_of(file_key), section.key_path(file_key),
                   message);
}

}  // namespace detail

namespace {

using detail::MapReader;
using detail::SceneFile;

GridSpec parse_grid(const MapReader& r) {
  GridSpec g;
  const Vec3 dims = r.vec3("dims", g.dims.cast<double>());
  if (dims != dims.array().round().matrix() || dims.minCoeff() < 1 || dims.maxCoeff() > 65536)
    r.fail("dims", "expected three whole numbers in [1, 65536]");
  g.dims = dims.cast<int>();
  g.cell_size = r.positive("cell_size_m", g.cell_size);
  g.origin = r.vec3("origin", g.origin);
  detail::located(r, [&] { g.validate("grid"); });
  return g;
}

EquilateralRigParams parse_rig(const MapReader& r) {
  EquilateralRigParams p;
  p.baseline_m = r.number("baseline_m", p.baseline_m);
  p.width = r.integer("width", p.width);
  p.height = r.integer("height", p.height);
  p.hfov_rad = r.angle_deg("hfov_deg", p.hfov_rad);
  p.pitch_rad = r.angle_deg("pitch_deg", p.pitch_rad);
  detail::located(r, [&] { p.validate(); });
  return p;
}

/// Position and orientation of a body frame (x forward, z up) from position/yaw/pitch/roll.
Pose parse_body_pose(const MapReader& r, const Vec3& default_position, double default_pitch) {
  const Vec3 position = r.vec3("position", default_position);
  return make_pose(position, r.angle_deg("yaw_deg", 0.0), r.angle_deg("pitch_deg", default_pitch),
                   r.angle_deg("roll_deg", 0.0));
}

ProjectorParams parse_projector(const MapReader& r, ProjectorParams p) {
  p.enabled = r.boolean("enabled", p.enabled);
  // The file gives the projector as a body frame (x forward); store its optical frame.
  Pose T_rig_body = parse_body_pose(r, p.T_rig_projector.translation(), 0.0);
  p.T_rig_projector = T_rig_body;
  p.T_rig_projector.linear() = T_rig_body.linear() * R_body_optical();
  p.hfov_rad = r.angle_deg("hfov_deg", p.hfov_rad);
  p.vfov_rad = r.angle_deg("vfov_deg", p.vfov_rad);
  p.intensity = r.number("intensity", p.intensity);
  p.pattern_px = r.integer("pattern_px", p.pattern_px);
  p.blob_px = r.number("blob_px", p.blob_px);
  const int seed = r.integer("seed", int(p.seed));
  if (seed < 0) r.fail("seed", "must be zero or positive");
  p.seed = std::uint64_t(seed);
  detail::located(r, [&] { p.validate(); });
  return p;
}

/// Refuses each of `keys` that the section has: they have no meaning for its kind of path.
void refuse_keys(const MapReader& r, std::initializer_list<const char*> keys, const char* why) {
  for (const char* key : keys)
    if (r.has(key)) r.fail(key, why);
}

TraverseParams parse_traverse(const MapReader& r) {
  TraverseParams t;
  if (r.has("waypoints") && r.has("poses_file"))
    r.fail("poses_file", "give either waypoints or poses_file, not both");
  if (r.has("poses_file")) {
    refuse_keys(r, {"start", "direction_deg", "spacing_m", "rig_height_m", "facing"},
                "has no meaning with poses_file (each line is a whole rig pose)");
    t.kind = TraverseParams::Kind::kPoses;
    t.poses_file = r.existing_file("poses_file");
    t.poses = io::read_trajectory(t.poses_file);
    t.stops = r.integer("stops", int(std::min<std::size_t>(t.poses.size(), 100000)));
    t.headings = r.integer("headings", 1);
    detail::located(r, [&] { t.validate(); });
    return t;
  }
  if (r.has("waypoints")) {
    refuse_keys(r, {"start"}, "has no meaning with waypoints (the path starts at the first)");
    t.kind = TraverseParams::Kind::kWaypoints;
    t.waypoints = r.points("waypoints");
    t.facing = TraverseParams::Facing::kPath;
    const std::string facing = r.text("facing", "path");
    if (facing == "fixed")
      t.facing = TraverseParams::Facing::kFixed;
    else if (facing != "path")
      r.fail("facing", "expected 'path' or 'fixed', got '" + facing + "'");
  } else {
    refuse_keys(r, {"facing"}, "needs waypoints (a straight line faces its direction)");
    const Vec2 start = r.has("start") ? r.vec2("start") : Vec2(t.start.x(), t.start.y());
    t.start = Vec3(start.x(), start.y(), 0.0);
  }
  t.direction_rad = r.angle_deg("direction_deg", t.direction_rad);
  t.spacing_m = r.number("spacing_m", t.spacing_m);
  // Along waypoints, the stops that fit unless the file asks for fewer.
  const int fit =
      t.kind == TraverseParams::Kind::kWaypoints
          ? int(std::min<std::size_t>(stops_along(t.waypoints, t.spacing_m).size(), 100000))
          : t.stops;
  t.stops = r.integer("stops", fit);
  t.headings = r.integer("headings", t.headings);
  t.rig_height_m = r.number("rig_height_m", t.rig_height_m);
  detail::located(r, [&] { t.validate(); });
  return t;
}

ImperfectionParams parse_imperfections(const MapReader& r) {
  ImperfectionParams p;
  if (!r.boolean("enabled", true)) p.disable_all();
  p.distortion = r.boolean("distortion", p.distortion);
  p.k1_max = r.number("k1_max", p.k1_max);
  p.principal_offset = r.boolean("principal_offset", p.principal_offset);
  p.principal_offset_px = r.number("principal_offset_px", p.principal_offset_px);
  p.misalignment = r.boolean("misalignment", p.misalignment);
  p.misalignment_rad = r.angle_deg("misalignment_deg", p.misalignment_rad);
  p.gamma = r.boolean("gamma", p.gamma);
  p.gamma_spread = r.number("gamma_spread", p.gamma_spread);
  p.noise = r.boolean("noise", p.noise);
  p.noise_sigma = r.number("noise_sigma", p.noise_sigma);
  p.blur = r.boolean("blur", p.blur);
  p.blur_px = r.number("blur_px", p.blur_px);
  p.calibration_residual_px = r.number("calibration_residual_px", p.calibration_residual_px);
  detail::located(r, [&] { p.validate(); });
  return p;
}

std::vector<Pose> parse_overhead(const YAML::Node& node, const SceneFile& file) {
  std::vector<Pose> poses;
  const auto items = detail::sequence(node, "overhead", file);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapReader r(items[i], "overhead[" + std::to_string(i) + "]", file);
    if (!r.has("position")) r.fail("position", "required key is missing");
    poses.push_back(parse_body_pose(r, Vec3::Zero(), M_PI / 4));
    r.finish();
  }
  return poses;
}

TrainingCameraParams parse_training_camera(const MapReader& r) {
  TrainingCameraParams p;
  p.position = r.vec3("position", p.position);
  p.yaw_rad = r.angle_deg("yaw_deg", 0.0);
  p.pitch_rad = r.angle_deg("pitch_deg", p.pitch_rad);
  p.width = r.integer("width", p.width);
  p.height = r.integer("height", p.height);
  p.hfov_rad = r.angle_deg("hfov_deg", p.hfov_rad);
  detail::located(r, [&] { p.validate(); });
  return p;
}

YAML::Node read_yaml(std::istream& in, const std::string& path) {
  try {
    return YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw InputError(path, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
}

/// Run a section parser on a nested map when the key is present.
template <class T, class F>
void section(const MapReader& top, const std::string& key, T& out, F&& parse) {
  if (!top.has(key)) return;
  const MapReader r(top.child(key), key, top.file());
  out = parse(r);
  r.finish();
}

Scene parse_scene(std::istream& in, const std::string& path) {
  const SceneFile file{path, std::filesystem::path(path).parent_path().string()};
  const YAML::Node root = read_yaml(in, path);
  const MapReader top(root, "", file);
  Scene scene;
  scene.path = path;
  scene.name = top.text("name", std::filesystem::path(path).stem().string());
  scene.floor_z = top.number("floor_z", 0.0);
  scene.world.ambient = top.number("ambient", scene.world.ambient);
  if (!(scene.world.ambient >= 0.0 && scene.world.ambient <= 1.0))
    top.fail("ambient", "must be in [0, 1]");
  scene.world.background = top.vec3("background", scene.world.background);
  if (!(scene.world.background.minCoeff() >= 0.0))
    top.fail("background", "channels must be zero or positive");
  scene.projector.T_rig_projector = make_pose(Vec3(0.02, 0.0, 0.0), 0.0);
  scene.projector.T_rig_projector.linear() = R_body_optical();
  section(top, "grid", scene.grid, parse_grid);
  section(top, "rig", scene.rig, parse_rig);
  section(top, "projector", scene.projector,
          [&](const MapReader& r) { return parse_projector(r, scene.projector); });
  section(top, "traverse", scene.traverse, parse_traverse);
  section(top, "imperfections", scene.imperfections, parse_imperfections);
  section(top, "robot", scene.robot, detail::parse_robot);
  section(top, "training_camera", scene.training_camera, parse_training_camera);
  if (top.has("overhead")) scene.overhead = parse_overhead(top.child("overhead"), file);
  if (!top.has("materials")) top.fail("materials", "required key is missing");
  detail::parse_materials(top.child("materials"), file, scene.world);
  if (top.has("lights")) detail::parse_lights(top.child("lights"), file, scene.world);
  if (!top.has("objects")) top.fail("objects", "required key is missing");
  detail::parse_objects(top.child("objects"), file, scene);
  top.finish();
  return scene;
}

}  // namespace

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!std::filesystem::is_regular_file(path) || !in) throw IoError(path, "cannot open scene file");
  return load_scene_from(in, path);
}

Scene load_scene_from(std::istream& in, const std::string& path) {
  try {
    return parse_scene(in, path);
  } catch (const YAML::Exception& e) {  // anything the typed reads did not anticipate
    throw InputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", e.msg);
  }
}

}  // namespace evg::sim

// The `objects` list of a scene file: parametric solids, plants and model files, each
// turned into world meshes with materials.
#include <map>
#include <set>

#include "evg/sim/scene_mesh_loader.hpp"
#include "evg/sim/scene_solids.hpp"
#include "scene_parse.hpp"

namespace evg::sim::detail {
namespace {

struct WallLine {
  std::vector<Vec2> points;
  bool closed = false;
  double thickness = 0.1;
  double base_z = 0.0;
};

struct Context {
  const SceneFile& file;
  Scene& scene;
  std::map<std::string, WallLine> walls;
  std::set<std::string> names;
};

int material_of(const MapReader& r, const World& world, const std::string& key = "material") {
  const std::string name = r.text(key);
  const int index = world.material_index(name);
  if (index < 0) r.fail(key, "no material named '" + name + "' in 'materials'");
  return index;
}

// The object a mesh belongs to is the scene object being parsed: the last one named.
void add(Context& c, Mesh mesh, const std::string& name, int material) {
  mesh.name = name;
  mesh.material = material;
  mesh.object = int(c.scene.world.objects.size()) - 1;
  c.scene.world.meshes.push_back(std::move(mesh));
}

void parse_slab(const MapReader& r, Context& c, const std::string& name, bool ceiling) {
  const Vec2 lo = r.vec2("min"), hi = r.vec2("max");
  if (!(hi.x() > lo.x() && hi.y() > lo.y())) r.fail("max", "must exceed 'min' in x and y");
  const double thickness = r.positive("thickness_m", ceiling ? 0.05 : 0.04);
  const double z0 =
      ceiling ? c.scene.floor_z + r.positive("height_m", 2.6) : c.scene.floor_z - thickness;
  const Vec3 size(hi.x() - lo.x(), hi.y() - lo.y(), thickness);
  const Vec3 centre(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), z0 + thickness / 2);
  add(c, make_box(size, make_pose(centre, 0.0)), name, material_of(r, c.scene.world));
}

void parse_wall(const MapReader& r, Context& c, const std::string& name) {
  WallLine w;
  w.points = r.points("points");
  w.closed = r.boolean("closed", false);
  w.thickness = r.positive("thickness_m", 0.1);
  w.base_z = c.scene.floor_z + r.number("base_m", 0.0);
  const double height = r.positive("height_m", 2.6);
  std::vector<Mesh> segments = located(
      r, [&] { return make_wall(w.points, w.closed, w.thickness, w.base_z, w.base_z + height); });
  const int material = material_of(r, c.scene.world);
  for (std::size_t i = 0; i < segments.size(); ++i)
    add(c, std::move(segments[i]), name + "/" + std::to_string(i), material);
  c.walls[name] = w;
}

void parse_door(const MapReader& r, Context& c, const std::string& name) {
  const std::string wall_name = r.text("wall");
  const auto wall = c.walls.find(wall_name);
  if (wall == c.walls.end()) r.fail("wall", "no wall named '" + wall_name + "' above this door");
  const WallLine& w = wall->second;
  const int segments = int(w.points.size()) - (w.closed ? 0 : 1);
  const int s = r.integer("segment", 0);
  if (s < 0 || s >= segments)
    r.fail("segment", "must be in [0, " + std::to_string(segments - 1) + "]");
  DoorParams d;
  d.at_m = r.number("at_m");
  d.width_m = r.number("width_m", d.width_m);
  d.height_m = r.number("height_m", d.height_m);
  d.thickness_m = r.number("thickness_m", d.thickness_m);
  const std::string side = r.text("side", "left");
  if (side != "left" && side != "right") r.fail("side", "must be 'left' or 'right'");
  d.left_side = side == "left";
  const Vec2 a = w.points[std::size_t(s)], b = w.points[std::size_t(s + 1) % w.points.size()];
  Mesh mesh = located(r, [&] { return make_door(a, b, w.thickness, d, w.base_z); });
  add(c, std::move(mesh), name, material_of(r, c.scene.world));
}

/// Where a standing object's frame sits: `position: [x, y]` and `base_m` put its origin
/// (the centre of its footprint) on the floor or above it; yaw, pitch and roll turn it about
/// that origin (pitch and roll for clutter that settled tipped over).
Pose parse_standing_pose(const MapReader& r, const Scene& scene) {
  const Vec2 xy = r.vec2("position");
  return make_pose(Vec3(xy.x(), xy.y(), scene.floor_z + r.number("base_m", 0.0)),
                   r.angle_deg("yaw_deg", 0.0), r.angle_deg("pitch_deg", 0.0),
                   r.angle_deg("roll_deg", 0.0));
}

void parse_box(const MapReader& r, Context& c, const std::string& name) {
  const Vec3 size = r.vec3("size");
  if (!(size.minCoeff() > 0.0)) r.fail("size", "all edges must be positive");
  const Pose T_world_origin = parse_standing_pose(r, c.scene);
  Pose T = Pose::Identity();
  if (T_world_origin.linear()(2, 2) == 1.0) {  // upright: its centre straight above the origin
    const Vec3 o = T_world_origin.translation();
    T = make_pose(Vec3(o.x(), o.y(), o.z() + size.z() / 2), r.angle_deg("yaw_deg", 0.0));
  } else {
    T = T_world_origin * Eigen::Translation3d(0, 0, size.z() / 2);
  }
  add(c, make_box(size, T), name, material_of(r, c.scene.world));
}

void parse_chair(const MapReader& r, Context& c, const std::string& name) {
  ChairParams p;
  p.seat_width_m = r.number("seat_width_m", p.seat_width_m);
  p.seat_depth_m = r.number("seat_depth_m", p.seat_depth_m);
  p.seat_height_m = r.number("seat_height_m", p.seat_height_m);
  p.back_height_m = r.number("back_height_m", p.back_height_m);
  p.board_m = r.number("board_m", p.board_m);
  const Pose T_world_chair = parse_standing_pose(r, c.scene);
  const int material = material_of(r, c.scene.world);
  const std::vector<BoxPart> parts = located(r, [&] { return chair_boxes(p); });
  Mesh chair;
  for (const BoxPart& part : parts)
    append_mesh(chair, make_box(part.size, T_world_chair * part.T_solid_box));
  add(c, std::move(chair), name, material);
}

void parse_pillar(const MapReader& r, Context& c, const std::string& name) {
  const Vec2 xy = r.vec2("position");
  const double height = r.positive("height_m", 2.6), yaw = r.angle_deg("yaw_deg", 0.0);
  const double z0 = c.scene.floor_z + r.number("base_m", 0.0);
  if (r.has("size") && (r.has("sides") || r.has("radius_m")))
    r.fail("size", "give either 'size' (a square pillar) or 'sides' and 'radius_m'");
  Mesh mesh;
  if (r.has("size")) {
    const Vec2 size = r.vec2("size");
    if (!(size.minCoeff() > 0.0)) r.fail("size", "both edges must be positive");
    mesh = make_box(Vec3(size.x(), size.y(), height),
                    make_pose(Vec3(xy.x(), xy.y(), z0 + height / 2), yaw));
  } else {
    const int sides = r.integer("sides", 8);
    const double radius = r.positive("radius_m", 0.15);
    mesh = located(r, [&] { return make_ngon_prism(xy, radius, sides, z0, z0 + height, yaw); });
  }
  add(c, std::move(mesh), name, material_of(r, c.scene.world));
}

void parse_plant(const MapReader& r, Context& c, const std::string& name) {
  PlantParams p;
  p.position = r.vec2("position");
  p.pot_radius_m = r.number("pot_radius_m", p.pot_radius_m);
  p.pot_height_m = r.number("pot_height_m", p.pot_height_m);
  p.height_m = r.number("height_m", p.height_m);
  p.leaves = r.integer("leaves", p.leaves);
  p.leaf_length_m = r.number("leaf_length_m", p.leaf_length_m);
  p.leaf_width_m = r.number("leaf_width_m", p.leaf_width_m);
  p.leaf_thickness_m = r.number("leaf_thickness_m", p.leaf_thickness_m);
  const int seed = r.integer("seed", int(c.scene.world.meshes.size()));
  if (seed < 0) r.fail("seed", "must be zero or positive");
  p.seed = std::uint64_t(seed);
  const int pot = material_of(r, c.scene.world, "pot_material");
  const int leaf = material_of(r, c.scene.world, "leaf_material");
  const int stem = r.has("stem_material") ? material_of(r, c.scene.world, "stem_material") : leaf;
  const double z0 = c.scene.floor_z + r.number("base_m", 0.0);
  PlantMeshes plant = located(r, [&] { return make_plant(p, z0); });
  add(c, std::move(plant.pot), name + "/pot", pot);
  add(c, std::move(plant.stem), name + "/stem", stem);
  add(c, std::move(plant.leaves), name + "/leaves", leaf);
}

void parse_model(const MapReader& r, Context& c, const std::string& name) {
  const std::string path = r.existing_file("file");
  ModelPlacement place;
  const Vec2 xy = r.vec2("position");
  const Vec3 origin(xy.x(), xy.y(), c.scene.floor_z + r.number("base_m", 0.0));
  place.T_world_model = make_pose(origin, r.angle_deg("yaw_deg", 0.0),
                                  r.angle_deg("pitch_deg", 0.0), r.angle_deg("roll_deg", 0.0));
  place.scale = r.positive("scale", 1.0);
  place.y_up = r.boolean("y_up", false);
  const std::string solid = r.text("solid", "auto");
  if (solid != "auto" && solid != "true" && solid != "false")
    r.fail("solid", "must be auto, true or false");
  const int override_material = r.has("material") ? material_of(r, c.scene.world) : -1;
  LoadedModel model;
  try {
    model = load_model(path, place);
  } catch (const IoError& e) {
    r.fail("file", e.what());
  }
  World& world = c.scene.world;
  const int texture_base = int(world.textures.size()), material_base = int(world.materials.size());
  for (auto& t : model.textures) world.textures.push_back(std::move(t));
  if (override_material < 0)
    for (Material m : model.materials) {
      m.name = name + "/" + m.name;
      if (m.texture >= 0) m.texture += texture_base;
      world.materials.push_back(m);
    }
  for (std::size_t i = 0; i < model.meshes.size(); ++i) {
    Mesh& mesh = model.meshes[i];
    if (solid == "true" && !mesh.solid)
      r.fail("solid", "mesh " + std::to_string(i) + " of " + path + " is not closed");
    if (solid == "false") mesh.solid = false;
    const int material = override_material >= 0 ? override_material : material_base + mesh.material;
    add(c, std::move(mesh), name + "/" + std::to_string(i), material);
  }
}

using ObjectParser = void (*)(const MapReader&, Context&, const std::string&);

void parse_object(const MapReader& r, Context& c, std::size_t index) {
  static const std::map<std::string, ObjectParser> kTypes = {
      {"wall", parse_wall},
      {"door", parse_door},
      {"box", parse_box},
      {"chair", parse_chair},
      {"pillar", parse_pillar},
      {"plant", parse_plant},
      {"mesh", parse_model},
      {"floor",
       [](const MapReader& m, Context& x, const std::string& n) { parse_slab(m, x, n, false); }},
      {"ceiling",
       [](const MapReader& m, Context& x, const std::string& n) { parse_slab(m, x, n, true); }}};
  const std::string type = r.text("type");
  const auto it = kTypes.find(type);
  if (it == kTypes.end())
    r.fail("type", "unknown object type '" + type +
                       "' (floor, ceiling, wall, door, box, chair, pillar, plant or mesh)");
  const std::string name = r.text("name", type + std::to_string(index));
  if (!c.names.insert(name).second) r.fail("name", "object name '" + name + "' is used twice");
  c.scene.world.objects.push_back(name);
  it->second(r, c, name);
}

}  // namespace

void parse_objects(const YAML::Node& node, const SceneFile& file, Scene& scene) {
  Context c{file, scene, {}, {}};
  const auto items = sequence(node, "objects", file);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapReader r(items[i], "objects[" + std::to_string(i) + "]", file);
    parse_object(r, c, i);
    r.finish();
  }
}

}  // namespace evg::sim::detail

// Materials and lights of a scene file.
#include <map>

#include "evg/io/image_io.hpp"
#include "scene_parse.hpp"

namespace evg::sim::detail {
namespace {

/// Pattern names in the file and the defaults that make each one look right.
Material pattern_defaults(const MapReader& r) {
  static const std::map<std::string, Pattern> kNames = {
      {"paint", Pattern::kPaint}, {"carpet", Pattern::kCarpet},   {"wood", Pattern::kWoodGrain},
      {"leaf", Pattern::kLeaf},   {"checker", Pattern::kChecker}, {"image", Pattern::kImage}};
  const std::string name = r.text("pattern", r.has("texture") ? "image" : "paint");
  const auto it = kNames.find(name);
  if (it == kNames.end())
    r.fail("pattern",
           "unknown pattern '" + name + "' (paint, carpet, wood, leaf, checker or image)");
  Material m;
  m.pattern = it->second;
  switch (m.pattern) {
    case Pattern::kCarpet:
      m.colour = Vec3::Constant(0.25), m.colour2 = Vec3::Constant(0.55), m.scale_m = 0.004;
      break;
    case Pattern::kWoodGrain:
      m.colour = Vec3(0.45, 0.30, 0.18), m.colour2 = Vec3(0.60, 0.42, 0.26), m.scale_m = 0.008;
      m.contrast = 0.35;
      break;
    case Pattern::kLeaf:
      m.colour = Vec3(0.10, 0.32, 0.08), m.colour2 = Vec3(0.22, 0.50, 0.14), m.scale_m = 0.01;
      m.underside = 0.35;
      break;
    case Pattern::kChecker:
      m.colour = Vec3::Constant(0.9), m.colour2 = Vec3::Constant(0.1), m.scale_m = 0.05;
      break;
    default:
      break;
  }
  return m;
}

Material parse_material(const MapReader& r, World& world) {
  Material m = pattern_defaults(r);
  m.name = r.text("name");
  if (world.material_index(m.name) >= 0)
    r.fail("name", "material '" + m.name + "' is defined twice");
  m.colour = r.vec3("colour", m.colour);
  m.colour2 = r.vec3("colour2", m.colour2);
  m.scale_m = r.number("scale_m", m.scale_m);
  m.contrast = r.number("contrast", m.contrast);
  m.underside = r.number("underside", m.underside);
  const Vec3 axis = r.vec3("grain_axis", m.grain_axis);
  if (!(axis.norm() > 1e-9)) r.fail("grain_axis", "must not be zero");
  m.grain_axis = axis.normalized();
  if (m.pattern == Pattern::kImage) {
    if (!r.has("texture")) r.fail("texture", "an image material needs a texture file");
    const std::string path = r.existing_file("texture");
    try {
      world.textures.push_back(io::read_image_u8(path));
    } catch (const IoError& e) {
      r.fail("texture", e.what());
    }
    m.texture = int(world.textures.size() - 1);
  } else if (r.has("texture")) {
    r.fail("texture", "only pattern 'image' takes a texture");
  }
  located(r, [&] { m.validate(); });
  return m;
}

}  // namespace

void parse_materials(const YAML::Node& node, const SceneFile& file, World& world) {
  const auto items = sequence(node, "materials", file);
  if (items.empty()) throw InputError(file.path, line_of(node), "materials", "list is empty");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapReader r(items[i], "materials[" + std::to_string(i) + "]", file);
    world.materials.push_back(parse_material(r, world));
    r.finish();
  }
}

void parse_lights(const YAML::Node& node, const SceneFile& file, World& world) {
  const auto items = sequence(node, "lights", file);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapReader r(items[i], "lights[" + std::to_string(i) + "]", file);
    Light light;
    light.position = r.vec3("position");
    light.colour = r.vec3("colour", light.colour);
    if (!(light.colour.minCoeff() >= 0.0)) r.fail("colour", "channels must be zero or positive");
    light.intensity = r.positive("intensity", light.intensity, true);
    world.lights.push_back(light);
    r.finish();
  }
}

}  // namespace evg::sim::detail

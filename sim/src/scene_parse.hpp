#pragma once
// Private to the scene parser: the sections of a scene file, one function each.
#include <yaml-cpp/yaml.h>

#include "evg/core/error.hpp"
#include "evg/sim/scene.hpp"
#include "scene_reader.hpp"

namespace evg::sim::detail {

void parse_materials(const YAML::Node& node, const SceneFile& file, World& world);
void parse_lights(const YAML::Node& node, const SceneFile& file, World& world);
void parse_objects(const YAML::Node& node, const SceneFile& file, Scene& scene);
/// The `robot` map (scene_parse_robot.cpp).
[[nodiscard]] physics::RobotBody parse_robot(const MapReader& r);

/// Re-throws an error from a parameter struct's validate() (or a solid builder) at the
/// section's key and line in the scene file.
[[noreturn]] void relocate(const InputError& error, const MapReader& section);

/// Runs `f` (a validate() or a builder); its InputErrors come out located in the file.
template <class F>
auto located(const MapReader& section, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    relocate(e, section);
  }
}

}  // namespace evg::sim::detail

// The scene file's `robot` map: the body the rig rides on (docs/scenes.md).
#include "scene_parse.hpp"

namespace evg::sim::detail {

physics::RobotBody parse_robot(const MapReader& r) {
  physics::RobotBody robot;
  // The footprint is the point of the key: no default size is assumed.
  for (const char* key : {"radius_m", "height_m"})
    if (!r.has(key)) r.fail(key, "required key is missing");
  robot.radius_m = r.number("radius_m");
  robot.height_m = r.number("height_m");
  robot.clearance_m = r.number("clearance_m", robot.clearance_m);
  located(r, [&] { robot.validate(); });
  return robot;
}

}  // namespace evg::sim::detail

#pragma once
// The scene file text of a generated world (docs/scenes.md): stable formatting, so one seed
// gives the same bytes.
#include <string>
#include <vector>

#include "clutter.hpp"

namespace evg::worldgen::detail {

struct SceneText {
  std::string name;
  std::string comment;  ///< the file's opening comment (without '#')
  double spacing_m = 0.4;
  int headings = 4;
  double robot_radius_m = 0.25, robot_height_m = 0.8;
  std::vector<Pose> overhead;  ///< T_world_rig of the training triplets
};

/// Materials, lights and every object of the world; `palette` draws the paint colours (taken
/// by value: the same palette gives the same colours on every call).
[[nodiscard]] std::string scene_text(const SceneText& head, const Layout& layout,
                                     const Structure& structure,
                                     const std::vector<ClutterItem>& clutter, Rng palette);

/// A number as the file writes it: fixed to `decimals`, trailing zeros dropped, no "-0".
[[nodiscard]] std::string number(double value, int decimals = 4);

}  // namespace evg::worldgen::detail

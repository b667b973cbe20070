#pragma once
// Generated worlds (docs/worlds.md): a seed becomes an ordinary scene file -- corridors with
// corners and junctions, rooms behind doorways, doors, pillars, lights, clutter settled by
// physics and a traverse the robot's body can drive.
#include <cstdint>
#include <string>
#include <vector>

namespace evg::worldgen {

enum class Style {
  kCorridor,  ///< two or three corridor legs with corners, a side branch, a room or two
  kOffice,    ///< one or two long legs lined with rooms; the path visits some of them
  kLoop,      ///< a corridor ring around a block, rooms outside; the path closes the loop
};

/// "corridor", "office" or "loop"; throws evg::InputError (key "style") otherwise.
[[nodiscard]] Style parse_style(const std::string& name);
[[nodiscard]] const char* style_name(Style style);

struct GenerateOptions {
  std::uint64_t seed = 1;
  Style style = Style::kCorridor;
  bool clutter = true;        ///< drop and settle clutter (false: structure only)
  double robot_radius_m = 0.25;
  double robot_height_m = 0.8;
  int max_stops = 25;         ///< 4 headings each: 100 ground views
  void validate() const;      ///< throws evg::InputError (file "generate")
};

/// What one generation produced, besides the file.
struct GeneratedWorld {
  std::string scene_text;                ///< the whole scene file
  std::vector<std::string> asset_files;  ///< file names under the assets folder it refers to
  int attempts = 0;                      ///< layouts drawn until one passed every check
  int zones = 0, rooms = 0, doors = 0, pillars = 0, lights = 0;
  int clutter = 0;            ///< settled bodies written
  int clutter_dropped = 0;    ///< bodies removed because they came to rest on the path
  int settle_steps = 0;       ///< physics steps of the last settling
  double max_penetration_m = 0.0;
  double path_length_m = 0.0;
  int stops = 0;
  double extent_m[2] = {0, 0};  ///< floor plan size
};

/// Generates the world of `options.seed`: a pure function of the options and the asset files
/// (read from `assets_dir` for the clutter models' shapes). The scene refers to its models as
/// `assets/NAME` relative to itself; `work_dir` is an empty scratch folder it may use (the
/// scene is loaded from there to check the traverse). Throws evg::InputError for bad options
/// and evg::Error when no layout passes in a bounded number of attempts.
[[nodiscard]] GeneratedWorld generate_world(const GenerateOptions& options,
                                            const std::string& assets_dir,
                                            const std::string& work_dir);

}  // namespace evg::worldgen

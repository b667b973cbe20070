#pragma once
// Private to the scene parser: typed reads from one YAML map that remember which keys were
// used, so unknown keys are rejected, and that put file, line and key on every error.
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "evg/core/pose.hpp"

namespace evg::sim::detail {

struct SceneFile {
  std::string path;  ///< the scene file, as given
  std::string dir;   ///< its directory: relative paths resolve against it
};

class MapReader {
 public:
  /// `key_path` names the map in errors, e.g. "objects[3]"; throws unless `node` is a map.
  MapReader(const YAML::Node& node, std::string key_path, const SceneFile& file);

  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] double number(const std::string& key, double fallback) const;
  [[nodiscard]] double number(const std::string& key) const;  ///< required
  /// Degrees in the file, radians returned.
  [[nodiscard]] double angle_deg(const std::string& key, double fallback_rad) const;
  [[nodiscard]] int integer(const std::string& key, int fallback) const;
  [[nodiscard]] bool boolean(const std::string& key, bool fallback) const;
  [[nodiscard]] std::string text(const std::string& key) const;  ///< required
  [[nodiscard]] std::string text(const std::string& key, const std::string& fallback) const;
  [[nodiscard]] Vec2 vec2(const std::string& key) const;
  [[nodiscard]] Vec3 vec3(const std::string& key, const Vec3& fallback) const;
  [[nodiscard]] Vec3 vec3(const std::string& key) const;
  [[nodiscard]] std::vector<Vec2> points(const std::string& key) const;
  /// A file path, resolved against the scene's directory; must exist.
  [[nodiscard]] std::string existing_file(const std::string& key) const;
  /// A nested value (marks the key used); Null node if absent.
  [[nodiscard]] YAML::Node child(const std::string& key) const;

  /// Requires a number > 0 (or >= 0 if `allow_zero`) and returns it.
  [[nodiscard]] double positive(const std::string& key, double fallback,
                                bool allow_zero = false) const;

  /// Throws InputError at the key's line (the map's line if the key is absent).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  /// Rejects keys that no read asked for.
  void finish() const;

  [[nodiscard]] int line() const;
  [[nodiscard]] int line_of(const std::string& key) const;
  [[nodiscard]] std::string key_path(const std::string& key) const;
  [[nodiscard]] const SceneFile& file() const { return file_; }

 private:
  [[nodiscard]] YAML::Node value(const std::string& key) const;  ///< marks used; may be null
  [[nodiscard]] double to_number(const YAML::Node& v, const std::string& key) const;

  YAML::Node node_;
  std::string key_path_;
  const SceneFile& file_;
  mutable std::set<std::string> used_;
};

/// Line (1-based) of a node, 0 if unknown.
[[nodiscard]] int line_of(const YAML::Node& node);

/// Each element of a sequence (or an error naming `key_path` if it is not one).
[[nodiscard]] std::vector<YAML::Node> sequence(const YAML::Node& node, const std::string& key_path,
                                               const SceneFile& file);

}  // namespace evg::sim::detail

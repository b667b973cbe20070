#pragma once
// JSON forms of the geometry types (private to evg::io).
#include <nlohmann/json.hpp>

#include "evg/core/grid.hpp"
#include "evg/core/rig.hpp"

namespace evg::io::detail {

using nlohmann::json;

json to_json(const Pose& T);
json to_json(const CameraModel& c);
json to_json(const Rig& rig);
json to_json(const GridSpec& g);

/// Readers throw evg::InputError(file, 0, key path, ...) on a missing or ill-typed key.
Pose pose_from_json(const json& j, const std::string& file, const std::string& key);
CameraModel camera_from_json(const json& j, const std::string& file, const std::string& key);
Rig rig_from_json(const json& j, const std::string& file, const std::string& key);
GridSpec grid_from_json(const json& j, const std::string& file, const std::string& key);

/// j[key] with a clear error when missing or of the wrong type.
template <class T>
T get(const json& j, const char* key, const std::string& file, const std::string& where);

}  // namespace evg::io::detail

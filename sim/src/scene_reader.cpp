#include "scene_reader.hpp"

#include <cmath>
#include <filesystem>

#include "evg/core/error.hpp"

namespace evg::sim::detail {

int line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

std::vector<YAML::Node> sequence(const YAML::Node& node, const std::string& key_path,
                                 const SceneFile& file) {
  if (!node.IsSequence()) throw InputError(file.path, line_of(node), key_path, "expected a list");
  std::vector<YAML::Node> items;
  for (const auto& item : node) items.push_back(item);
  return items;
}

MapReader::MapReader(const YAML::Node& node, std::string key_path, const SceneFile& file)
    : node_(node), key_path_(std::move(key_path)), file_(file) {
  if (!node_.IsMap())
    throw InputError(file_.path, detail::line_of(node_), key_path_, "expected a map of key: value");
}

int MapReader::line() const { return detail::line_of(node_); }

int MapReader::line_of(const std::string& key) const {
  const YAML::Node v = node_[key];
  return v ? detail::line_of(v) : line();
}

std::string MapReader::key_path(const std::string& key) const {
  return key_path_.empty() ? key : key_path_ + "." + key;
}

void MapReader::fail(const std::string& key, const std::string& message) const {
  throw InputError(file_.path, line_of(key), key_path(key), message);
}

void MapReader::finish() const {
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const int at = detail::line_of(entry.first);
    if (!entry.first.IsScalar())
      throw InputError(file_.path, at, key_path_, "keys must be plain names");
    const std::string key = entry.first.Scalar();
    if (!seen.insert(key).second)
      throw InputError(file_.path, at, key_path(key), "key given twice");
    if (used_.count(key) == 0) throw InputError(file_.path, at, key_path(key), "unknown key");
  }
}

bool MapReader::has(const std::string& key) const { return bool(node_[key]); }

YAML::Node MapReader::value(const std::string& key) const {
  used_.insert(key);
  return node_[key];
}

YAML::Node MapReader::child(const std::string& key) const { return value(key); }

double MapReader::to_number(const YAML::Node& v, const std::string& key) const {
  double x = NAN;
  if (v.IsScalar()) {
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      x = NAN;
    }
  }
  if (!std::isfinite(x)) {
    const std::string got = v.IsScalar() ? "'" + v.Scalar() + "'" : "a list or map";
    throw InputError(file_.path, detail::line_of(v), key_path(key),
                     "expected a finite number, got " + got);
  }
  return x;
}

double MapReader::number(const std::string& key, double fallback) const {
  const YAML::Node v = value(key);
  return v ? to_number(v, key) : fallback;
}

double MapReader::number(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing");
  return number(key, 0.0);
}

double MapReader::positive(const std::string& key, double fallback, bool allow_zero) const {
  const double x = number(key, fallback);
  if (allow_zero ? !(x >= 0.0) : !(x > 0.0))
    fail(key, allow_zero ? "must be zero or positive" : "must be positive");
  return x;
}

double MapReader::angle_deg(const std::string& key, double fallback_rad) const {
  return number(key, fallback_rad * 180.0 / M_PI) * M_PI / 180.0;
}

int MapReader::integer(const std::string& key, int fallback) const {
  const double x = number(key, fallback);
  if (x != std::floor(x) || std::abs(x) > 1e9) fail(key, "expected a whole number");
  return int(x);
}

bool MapReader::boolean(const std::string& key, bool fallback) const {
  const YAML::Node v = value(key);
  if (!v) return fallback;
  try {
    if (v.IsScalar()) return v.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(key, "expected true or false");
}

std::string MapReader::text(const std::string& key, const std::string& fallback) const {
  const YAML::Node v = value(key);
  if (!v) return fallback;
  if (!v.IsScalar() || v.Scalar().empty()) fail(key, "expected a non-empty text value");
  return v.Scalar();
}

std::string MapReader::text(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing");
  return text(key, "");
}

namespace {
std::vector<double> numbers(const MapReader& r, const YAML::Node& v, const std::string& key,
                            std::size_t count) {
  if (!v.IsSequence() || v.size() != count)
    r.fail(key, "expected a list of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (const auto& item : v) {
    double x = NAN;
    try {
      if (item.IsScalar()) x = item.as<double>();
    } catch (const YAML::Exception&) {
    }
    if (!std::isfinite(x)) r.fail(key, "expected a list of " + std::to_string(count) + " numbers");
    out.push_back(x);
  }
  return out;
}
}  // namespace

Vec2 MapReader::vec2(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing");
  const auto v = numbers(*this, value(key), key, 2);
  return Vec2(v[0], v[1]);
}

Vec3 MapReader::vec3(const std::string& key, const Vec3& fallback) const {
  const YAML::Node node = value(key);
  if (!node) return fallback;
  const auto v = numbers(*this, node, key, 3);
  return Vec3(v[0], v[1], v[2]);
}

Vec3 MapReader::vec3(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing");
  return vec3(key, Vec3::Zero());
}

std::vector<Vec2> MapReader::points(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing");
  const YAML::Node v = value(key);
  if (!v.IsSequence()) fail(key, "expected a list of [x, y] points");
  std::vector<Vec2> out;
  for (const auto& item : v) {
    const auto xy = numbers(*this, item, key, 2);
    out.emplace_back(xy[0], xy[1]);
  }
  return out;
}

std::string MapReader::existing_file(const std::string& key) const {
  const std::string name = text(key);
  std::filesystem::path p(name);
  if (p.is_relative()) p = std::filesystem::path(file_.dir) / p;
  p = p.lexically_normal();
  if (!std::filesystem::is_regular_file(p)) fail(key, "file not found: " + p.string());
  return p.string();
}

}  // namespace evg::sim::detail

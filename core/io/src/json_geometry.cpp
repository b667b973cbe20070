#include "json_geometry.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "evg/core/error.hpp"

namespace evg::io::detail {

/// More cameras than any rig has: a count beyond it is a corrupt or hostile file.
constexpr std::size_t kMaxRigCameras = 64;
namespace {

template <class T>
struct IsIntegerVector : std::false_type {};
template <class T>
struct IsIntegerVector<std::vector<T>> : std::is_integral<T> {};

/// A JSON number as the integer type T, refused unless it is a whole number T holds:
/// nlohmann's own conversion of, say, 1e300 to int is undefined behaviour.
template <class T>
T whole_number(const json& v, const std::string& file, const std::string& path) {
  using Limits = std::numeric_limits<T>;
  const std::string range = "must be a whole number in [" + std::to_string(Limits::min()) + ", " +
                            std::to_string(Limits::max()) + "]";
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > std::uint64_t(Limits::max())) throw InputError(file, 0, path, range);
    return T(u);
  }
  if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i < 0 && !Limits::is_signed) throw InputError(file, 0, path, range);
    if (Limits::is_signed && (i < std::int64_t(Limits::min()) || i > std::int64_t(Limits::max())))
      throw InputError(file, 0, path, range);
    return T(i);
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    // max() + 1 is a power of two, exact as a double, unlike max() itself for 64 bits.
    if (!(d >= double(Limits::min()) && d < double(Limits::max()) + 1.0 && d == std::trunc(d)))
      throw InputError(file, 0, path, range);
    return T(d);
  }
  throw InputError(file, 0, path, "wrong type: " + range + ", got " + v.type_name());
}

}  // namespace

template <class T>
T get(const json& j, const char* key, const std::string& file, const std::string& where) {
  const std::string path = where.empty() ? key : where + "." + key;
  if (!j.is_object() || !j.contains(key)) throw InputError(file, 0, path, "missing");
  const json& v = j.at(key);
  if constexpr (std::is_integral_v<T>) {
    return whole_number<T>(v, file, path);
  } else if constexpr (IsIntegerVector<T>::value) {
    if (!v.is_array()) throw InputError(file, 0, path, "wrong type: must be an array");
    T out;
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(
          whole_number<typename T::value_type>(v[i], file, path + "[" + std::to_string(i) + "]"));
    return out;
  } else {
    try {
      return v.get<T>();
    } catch (const json::exception& e) {
      throw InputError(file, 0, path, std::string("wrong type: ") + e.what());
    }
  }
}
template double get<double>(const json&, const char*, const std::string&, const std::string&);
template int get<int>(const json&, const char*, const std::string&, const std::string&);
template std::uint64_t get<std::uint64_t>(const json&, const char*, const std::string&,
                                          const std::string&);
template std::string get<std::string>(const json&, const char*, const std::string&,
                                      const std::string&);
template std::vector<double> get<std::vector<double>>(const json&, const char*, const std::string&,
                                                      const std::string&);
template std::vector<int> get<std::vector<int>>(const json&, const char*, const std::string&,
                                                const std::string&);
template std::vector<std::string> get<std::vector<std::string>>(const json&, const char*,
                                                                const std::string&,
                                                                const std::string&);
template json get<json>(const json&, const char*, const std::string&, const std::string&);

namespace {
Vec3 vec3(const json& j, const char* key, const std::string& file, const std::string& where) {
  const auto v = get<std::vector<double>>(j, key, file, where);
  if (v.size() != 3) throw InputError(file, 0, where + "." + key, "needs 3 numbers");
  return Vec3(v[0], v[1], v[2]);
}
}  // namespace

json to_json(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  const Vec3 t = T.translation();
  return {{"translation", {t.x(), t.y(), t.z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

Pose pose_from_json(const json& j, const std::string& file, const std::string& key) {
  const Vec3 t = vec3(j, "translation", file, key);
  const auto q = get<std::vector<double>>(j, "quaternion_wxyz", file, key);
  if (q.size() != 4) throw InputError(file, 0, key + ".quaternion_wxyz", "needs 4 numbers");
  Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  if (std::abs(quat.norm() - 1.0) > 1e-6)
    throw InputError(file, 0, key + ".quaternion_wxyz", "is not a unit quaternion");
  Pose T = Pose::Identity();
  T.linear() = quat.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

json to_json(const CameraModel& c) {
  return {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy},
          {"cx", c.cx},       {"cy", c.cy},         {"k1", c.k1}, {"k2", c.k2}};
}

CameraModel camera_from_json(const json& j, const std::string& file, const std::string& key) {
  CameraModel c;
  c.width = get<int>(j, "width", file, key);
  c.height = get<int>(j, "height", file, key);
  c.fx = get<double>(j, "fx", file, key);
  c.fy = get<double>(j, "fy", file, key);
  c.cx = get<double>(j, "cx", file, key);
  c.cy = get<double>(j, "cy", file, key);
  c.k1 = get<double>(j, "k1", file, key);
  c.k2 = get<double>(j, "k2", file, key);
  c.validate(file + ": " + key);
  return c;
}

json to_json(const Rig& rig) {
  json cams = json::array();
  for (const auto& c : rig.cameras)
    cams.push_back(
        {{"name", c.name}, {"model", to_json(c.model)}, {"T_rig_camera", to_json(c.T_rig_camera)}});
  return {{"cameras", cams}};
}

Rig rig_from_json(const json& j, const std::string& file, const std::string& key) {
  const json cams = get<json>(j, "cameras", file, key);
  if (!cams.is_array() || cams.empty())
    throw InputError(file, 0, key + ".cameras", "needs at least one camera");
  if (cams.size() > kMaxRigCameras)
    throw InputError(file, 0, key + ".cameras",
                     std::to_string(cams.size()) + " cameras, more than the " +
                         std::to_string(kMaxRigCameras) + " a rig may have");
  Rig rig;
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const std::string where = key + ".cameras[" + std::to_string(i) + "]";
    RigCamera c;
    c.name = get<std::string>(cams[i], "name", file, where);
    c.model = camera_from_json(get<json>(cams[i], "model", file, where), file, where + ".model");
    c.T_rig_camera = pose_from_json(get<json>(cams[i], "T_rig_camera", file, where), file,
                                    where + ".T_rig_camera");
    rig.cameras.push_back(c);
  }
  return rig;
}

json to_json(const GridSpec& g) {
  return {{"dims", {g.dims.x(), g.dims.y(), g.dims.z()}},
          {"cell_size", g.cell_size},
          {"origin", {g.origin.x(), g.origin.y(), g.origin.z()}}};
}

GridSpec grid_from_json(const json& j, const std::string& file, const std::string& key) {
  GridSpec g;
  const auto d = get<std::vector<int>>(j, "dims", file, key);
  if (d.size() != 3) throw InputError(file, 0, key + ".dims", "needs 3 integers");
  g.dims = CellIndex(d[0], d[1], d[2]);
  g.cell_size = get<double>(j, "cell_size", file, key);
  g.origin = vec3(j, "origin", file, key);
  g.validate(file + ": " + key);
  return g;
}

}  // namespace evg::io::detail

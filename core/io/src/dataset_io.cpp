#include <filesystem>
#include <fstream>
#include <unordered_set>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/read_limits.hpp"
#include "json_geometry.hpp"

namespace evg::io {
using detail::get;
using detail::json;

const char* to_string(ViewKind k) {
  switch (k) {
    case ViewKind::kGround:
      return "ground";
    case ViewKind::kOverhead:
      return "overhead";
    case ViewKind::kTraining:
      return "training";
  }
  return "?";
}

namespace {

json parse_json(std::istream& in, const std::string& file) {
  check_json_size(file, remaining_bytes(in, file));
  try {
    return json::parse(in);
  } catch (const json::exception& e) {  // parse_error; out_of_range for 1e999
    throw IoError(file, std::string("not valid JSON: ") + e.what());
  }
}

json load_json(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw IoError(file, "cannot open (is this a data set directory?)");
  return parse_json(in, file);
}

void save_json(const std::string& file, const json& j) {
  write_atomically(file, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << j.dump(1) << "\n";
    if (!out.flush()) throw IoError(file, "write failed");
  });
}

int check_schema(const json& j, const std::string& file, const char* format) {
  if (get<std::string>(j, "format", file, "") != format)
    throw InputError(file, 0, "format", std::string("is not '") + format + "'");
  const int v = get<int>(j, "schema_version", file, "");
  if (v < kOldestDatasetSchemaVersion || v > kDatasetSchemaVersion)
    throw InputError(file, 0, "schema_version",
                     "is " + std::to_string(v) + "; this build reads " +
                         std::to_string(kOldestDatasetSchemaVersion) + " to " +
                         std::to_string(kDatasetSchemaVersion));
  return v;
}

ViewKind kind_from(const std::string& s, const std::string& file, const std::string& where) {
  if (s == "ground") return ViewKind::kGround;
  if (s == "overhead") return ViewKind::kOverhead;
  if (s == "training") return ViewKind::kTraining;
  throw InputError(file, 0, where + ".kind",
                   "must be 'ground', 'overhead' or 'training', got '" + s + "'");
}

void check_per_camera(const std::vector<std::string>& v, std::size_t n, const std::string& file,
                      const std::string& key) {
  if (!v.empty() && v.size() != n)
    throw InputError(
        file, 0, key,
        "lists " + std::to_string(v.size()) + " images for " + std::to_string(n) + " cameras");
}

/// The data set's JSON read field by field; each check names the key it refuses.
Dataset read_dataset_json(const json& j, const std::string& dir, const std::string& file) {
  const int version = check_schema(j, file, "evgrid-dataset");
  Dataset d;
  d.schema_version = version;
  d.root = dir;
  d.name = get<std::string>(j, "name", file, "");
  d.seed = get<std::uint64_t>(j, "seed", file, "");
  d.grid = detail::grid_from_json(get<json>(j, "grid", file, ""), file, "grid");
  // Mapping holds the grid as float log-odds (and as much again while it works).
  check_fits_in_memory(file, "grid", std::uint64_t(d.grid.cell_count()) * sizeof(float));
  d.floor_z = get<double>(j, "floor_z", file, "");
  d.rig = detail::rig_from_json(get<json>(j, "rig", file, ""), file, "rig");
  if (j.contains("training_rig")) {
    d.training_rig = detail::rig_from_json(j["training_rig"], file, "training_rig");
    if (d.training_rig.size() != 1)
      throw InputError(file, 0, "training_rig.cameras",
                       "has " + std::to_string(d.training_rig.size()) + " cameras; needs one");
  }
  const json views = get<json>(j, "views", file, "");
  if (!views.is_array()) throw InputError(file, 0, "views", "must be an array of views");
  std::unordered_set<std::string> ids;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string where = "views[" + std::to_string(i) + "]";
    const json& v = views[i];
    if (!v.is_object()) throw InputError(file, 0, where, "must be an object");
    ViewRecord r;
    r.id = get<std::string>(v, "id", file, where);
    if (!ids.insert(r.id).second)
      throw InputError(file, 0, where + ".id", "'" + r.id + "' is the id of an earlier view too");
    r.kind = kind_from(get<std::string>(v, "kind", file, where), file, where);
    r.stop = get<int>(v, "stop", file, where);
    r.heading_rad = get<double>(v, "heading_rad", file, where);
    r.T_world_rig = detail::pose_from_json(get<json>(v, "T_world_rig", file, where), file,
                                           where + ".T_world_rig");
    r.textured = get<std::vector<std::string>>(v, "textured", file, where);
    r.plain = get<std::vector<std::string>>(v, "plain", file, where);
    if (r.kind == ViewKind::kTraining) {
      if (d.training_rig.size() == 0)
        throw InputError(file, 0, where + ".kind",
                         "is 'training' but the data set has no training_rig");
      if (r.stop < 0) throw InputError(file, 0, where + ".stop", "a training view needs its stop");
      if (!r.textured.empty())
        throw InputError(file, 0, where + ".textured", "a training view has no textured images");
    }
    check_per_camera(r.textured, d.rig_of(r).size(), file, where + ".textured");
    check_per_camera(r.plain, d.rig_of(r).size(), file, where + ".plain");
    d.views.push_back(std::move(r));
  }
  return d;
}

}  // namespace

Dataset read_dataset(const std::string& dir) {
  const std::string file = dir + "/dataset.json";
  std::ifstream in(file);
  if (!in) throw IoError(file, "cannot open (is this a data set directory?)");
  return read_dataset_from(in, dir);
}

Dataset read_dataset_from(std::istream& dataset_json, const std::string& dir) {
  const std::string file = dir + "/dataset.json";
  const json j = parse_json(dataset_json, file);
  try {
    return read_dataset_json(j, dir, file);
  } catch (const json::exception& e) {  // a value of the wrong type where no check named it
    throw InputError(file, 0, "", std::string("malformed: ") + e.what());
  }
}

void write_dataset(const std::string& dir, const Dataset& d) {
  json views = json::array();
  for (const auto& r : d.views)
    views.push_back({{"id", r.id},
                     {"kind", to_string(r.kind)},
                     {"stop", r.stop},
                     {"heading_rad", r.heading_rad},
                     {"T_world_rig", detail::to_json(r.T_world_rig)},
                     {"textured", r.textured},
                     {"plain", r.plain}});
  json j = {{"format", "evgrid-dataset"},
            {"schema_version", kDatasetSchemaVersion},
            {"name", d.name},
            {"seed", d.seed},
            {"grid", detail::to_json(d.grid)},
            {"floor_z", d.floor_z},
            {"rig", detail::to_json(d.rig)},
            {"views", views}};
  if (d.training_rig.size() > 0) j["training_rig"] = detail::to_json(d.training_rig);
  save_json(dir + "/dataset.json", j);
}

DatasetTruth read_truth(const std::string& dir) {
  const std::string file = dir + "/truth/truth.json";
  const json j = load_json(file);
  const int version = check_schema(j, file, "evgrid-truth");
  DatasetTruth t;
  t.rig = detail::rig_from_json(get<json>(j, "rig", file, ""), file, "rig");
  if (j.contains("training_rig"))
    t.training_rig = detail::rig_from_json(j["training_rig"], file, "training_rig");
  const json cams = get<json>(j, "imperfections", file, "");
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const std::string where = "imperfections[" + std::to_string(i) + "]";
    CameraImperfections c;
    const auto g = get<std::vector<double>>(cams[i], "gamma", file, where);
    if (g.size() != 3) throw InputError(file, 0, where + ".gamma", "needs 3 numbers");
    c.gamma = Vec3(g[0], g[1], g[2]);
    c.noise_sigma = get<double>(cams[i], "noise_sigma", file, where);
    c.blur_x_px = get<double>(cams[i], "blur_x_px", file, where);
    c.blur_y_px = get<double>(cams[i], "blur_y_px", file, where);
    t.cameras.push_back(c);
  }
  t.calibration_residual_px = get<double>(j, "calibration_residual_px", file, "");
  const json pn = get<json>(j, "pose_noise", file, "");
  t.pose_noise.jitter_m = get<double>(pn, "jitter_m", file, "pose_noise");
  t.pose_noise.jitter_rad = get<double>(pn, "jitter_rad", file, "pose_noise");
  t.pose_noise.drift_m_per_stop = get<double>(pn, "drift_m_per_stop", file, "pose_noise");
  t.pose_noise.drift_rad_per_stop = get<double>(pn, "drift_rad_per_stop", file, "pose_noise");
  // The per-stop term came later: data sets without it had none.
  if (pn.contains("stop_m")) t.pose_noise.stop_m = get<double>(pn, "stop_m", file, "pose_noise");
  if (pn.contains("stop_rad"))
    t.pose_noise.stop_rad = get<double>(pn, "stop_rad", file, "pose_noise");
  t.material_names = get<std::vector<std::string>>(j, "material_names", file, "");
  if (version >= 2) t.instance_names = get<std::vector<std::string>>(j, "instance_names", file, "");
  const json views = get<json>(j, "views", file, "");
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string where = "views[" + std::to_string(i) + "]";
    TruthView v;
    v.id = get<std::string>(views[i], "id", file, where);
    v.T_world_rig = detail::pose_from_json(get<json>(views[i], "T_world_rig", file, where), file,
                                           where + ".T_world_rig");
    v.depth = get<std::vector<std::string>>(views[i], "depth", file, where);
    v.material = get<std::vector<std::string>>(views[i], "material", file, where);
    if (version >= 2) v.instance = get<std::vector<std::string>>(views[i], "instance", file, where);
    // A training view has the training camera's one image of each kind.
    const std::size_t n = t.training_rig.size() > 0 && v.depth.size() == 1 ? 1 : t.rig.size();
    check_per_camera(v.depth, n, file, where + ".depth");
    check_per_camera(v.material, n, file, where + ".material");
    check_per_camera(v.instance, n, file, where + ".instance");
    t.views.push_back(std::move(v));
  }
  t.occupancy = get<std::string>(j, "occupancy", file, "");
  t.albedo = get<std::string>(j, "albedo", file, "");
  return t;
}

void write_truth(const std::string& dir, const DatasetTruth& t) {
  json cams = json::array();
  for (const auto& c : t.cameras)
    cams.push_back({{"gamma", {c.gamma.x(), c.gamma.y(), c.gamma.z()}},
                    {"noise_sigma", c.noise_sigma},
                    {"blur_x_px", c.blur_x_px},
                    {"blur_y_px", c.blur_y_px}});
  json views = json::array();
  for (const auto& v : t.views)
    views.push_back({{"id", v.id},
                     {"T_world_rig", detail::to_json(v.T_world_rig)},
                     {"depth", v.depth},
                     {"material", v.material},
                     {"instance", v.instance}});
  json j = {{"format", "evgrid-truth"},
            {"schema_version", kDatasetSchemaVersion},
            {"rig", detail::to_json(t.rig)},
            {"imperfections", cams},
            {"calibration_residual_px", t.calibration_residual_px},
            {"pose_noise",
             {{"jitter_m", t.pose_noise.jitter_m},
              {"jitter_rad", t.pose_noise.jitter_rad},
              {"drift_m_per_stop", t.pose_noise.drift_m_per_stop},
              {"drift_rad_per_stop", t.pose_noise.drift_rad_per_stop},
              {"stop_m", t.pose_noise.stop_m},
              {"stop_rad", t.pose_noise.stop_rad}}},
            {"material_names", t.material_names},
            {"instance_names", t.instance_names},
            {"views", views},
            {"occupancy", t.occupancy},
            {"albedo", t.albedo}};
  if (t.training_rig.size() > 0) j["training_rig"] = detail::to_json(t.training_rig);
  save_json(dir + "/truth/truth.json", j);
}

}  // namespace evg::io

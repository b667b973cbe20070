#include "evg/io/calibration_io.hpp"

#include <fstream>

#include "evg/core/colour_gamma.hpp"
#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/read_limits.hpp"
#include "json_geometry.hpp"

namespace evg::io {
using detail::get;
using detail::json;

namespace {

constexpr const char* kFormat = "evgrid-calibration";

json parse_stream(std::istream& in, const std::string& path) {
  check_json_size(path, remaining_bytes(in, path));
  try {
    return json::parse(in);
  } catch (const json::exception& e) {  // parse_error; out_of_range for 1e999
    throw IoError(path, std::string("not valid JSON: ") + e.what());
  }
}

json vec3s_to_json(const std::vector<Vec3>& v) {
  json a = json::array();
  for (const Vec3& x : v) a.push_back({x[0], x[1], x[2]});
  return a;
}

json colour_to_json(const ColourCalibration& c) {
  json samples = json::array();
  for (const auto& s : c.samples) samples.push_back({s[0], s[1], s[2]});
  return {{"reference_camera", c.reference_camera},
          {"views", c.views},
          {"gamma", vec3s_to_json(c.gamma)},
          {"samples", samples},
          {"rms_grey", vec3s_to_json(c.rms_grey)}};
}

// One triple per rig camera under colour.KEY.
std::vector<std::vector<double>> triples(const json& colour, const char* key, std::size_t cameras,
                                         const std::string& file) {
  const json a = get<json>(colour, key, file, "colour");
  const std::string where = std::string("colour.") + key;
  if (!a.is_array() || a.size() != cameras)
    throw InputError(file, 0, where,
                     "needs one [r, g, b] per rig camera (" + std::to_string(cameras) + ")");
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!a[i].is_array() || a[i].size() != 3 || !a[i][0].is_number() || !a[i][1].is_number() ||
        !a[i][2].is_number())
      throw InputError(file, 0, at, "needs 3 numbers");
    out.push_back({a[i][0].get<double>(), a[i][1].get<double>(), a[i][2].get<double>()});
  }
  return out;
}

ColourCalibration colour_from_json(const json& j, std::size_t cameras, const std::string& file) {
  ColourCalibration c;
  c.reference_camera = get<int>(j, "reference_camera", file, "colour");
  if (c.reference_camera < 0 || std::size_t(c.reference_camera) >= cameras)
    throw InputError(file, 0, "colour.reference_camera",
                     std::to_string(c.reference_camera) + " is not a camera of the rig");
  c.views = get<int>(j, "views", file, "colour");
  for (const auto& g : triples(j, "gamma", cameras, file)) c.gamma.emplace_back(g[0], g[1], g[2]);
  validate_colour_gammas(c.gamma, file, "colour.gamma");
  if (c.gamma[std::size_t(c.reference_camera)] != Vec3(1, 1, 1))
    throw InputError(file, 0, "colour.gamma[" + std::to_string(c.reference_camera) + "]",
                     "the reference camera's gammas must be 1");
  for (const auto& s : triples(j, "samples", cameras, file)) {
    for (double v : s)
      if (!(v >= 0 && v <= 2e9 && v == std::floor(v)))
        throw InputError(file, 0, "colour.samples", "needs whole counts >= 0");
    c.samples.push_back({int(s[0]), int(s[1]), int(s[2])});
  }
  for (const auto& r : triples(j, "rms_grey", cameras, file)) {
    for (double v : r)
      if (!(v >= 0 && v <= 255)) throw InputError(file, 0, "colour.rms_grey", "needs 0..255");
    c.rms_grey.emplace_back(r[0], r[1], r[2]);
  }
  return c;
}

RigChoiceRecord rig_choice_from_json(const json& j, const std::string& file) {
  RigChoiceRecord r;
  r.kept = get<std::string>(j, "kept", file, "rig_choice");
  if (r.kept != "fitted" && r.kept != "reported")
    throw InputError(file, 0, "rig_choice.kept", "must be \"fitted\" or \"reported\"");
  r.reason = get<std::string>(j, "reason", file, "rig_choice");
  r.tolerance_px = get<double>(j, "tolerance_px", file, "rig_choice");
  r.correction_px = get<std::vector<double>>(j, "correction_px", file, "rig_choice");
  return r;
}

}  // namespace

void write_calibration(const std::string& path, const CalibrationFile& c) {
  json j = {{"format", kFormat},
            {"schema_version", kCalibrationSchemaVersion},
            {"dataset", c.dataset},
            {"method", c.method},
            {"views", c.views},
            {"observations", c.observations},
            {"rms_per_round_px", c.rms_per_round_px},
            {"rig", detail::to_json(c.rig)},
            {"colour", nullptr}};  // null: no colour correction
  if (!c.colour.empty()) {
    const ColourCalibration& k = c.colour;
    if (k.gamma.size() != c.rig.size() || k.samples.size() != c.rig.size() ||
        k.rms_grey.size() != c.rig.size())
      throw ShapeError("write_calibration: colour needs gamma, samples and rms_grey per camera");
    validate_colour_gammas(k.gamma, path, "colour.gamma");
    j["colour"] = colour_to_json(k);
  }
  if (!c.rig_choice.empty())
    j["rig_choice"] = {{"kept", c.rig_choice.kept},
                       {"reason", c.rig_choice.reason},
                       {"tolerance_px", c.rig_choice.tolerance_px},
                       {"correction_px", c.rig_choice.correction_px}};
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << j.dump(1) << "\n";
    if (!out.flush()) throw IoError(path, "write failed");
  });
}

CalibrationFile read_calibration(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open calibration file");
  return read_calibration_from(in, path);
}

CalibrationFile read_calibration_from(std::istream& in, const std::string& path) {
  const json j = parse_stream(in, path);
  if (!j.is_object()) throw InputError(path, 0, "", "must be a JSON object");
  if (get<std::string>(j, "format", path, "") != kFormat)
    throw InputError(path, 0, "format", std::string("is not '") + kFormat + "'");
  const int version = get<int>(j, "schema_version", path, "");
  if (version < 1 || version > kCalibrationSchemaVersion)
    throw InputError(path, 0, "schema_version",
                     std::to_string(version) + " is not supported (this build reads 1 to " +
                         std::to_string(kCalibrationSchemaVersion) + ")");
  CalibrationFile c;
  c.dataset = get<std::string>(j, "dataset", path, "");
  c.method = get<std::string>(j, "method", path, "");
  c.views = get<int>(j, "views", path, "");
  c.observations = get<int>(j, "observations", path, "");
  c.rms_per_round_px = get<std::vector<double>>(j, "rms_per_round_px", path, "");
  c.rig = detail::rig_from_json(get<json>(j, "rig", path, ""), path, "rig");
  for (const RigCamera& cam : c.rig.cameras) cam.model.validate(path + ": rig." + cam.name);
  // Schema 1 files have no colour; in schema 2 the key is there, null when none was fitted.
  if (version >= 2) {
    const json colour = get<json>(j, "colour", path, "");
    if (!colour.is_null()) c.colour = colour_from_json(colour, c.rig.size(), path);
  }
  if (j.contains("rig_choice")) c.rig_choice = rig_choice_from_json(j["rig_choice"], path);
  return c;
}

void apply_calibration(Dataset& dataset, const CalibrationFile& c, const std::string& file,
                       bool colour) {
  if (c.rig.size() != dataset.rig.size())
    throw InputError(file, 0, "rig.cameras",
                     std::to_string(c.rig.size()) + " cameras, but the data set has " +
                         std::to_string(dataset.rig.size()));
  for (std::size_t i = 0; i < c.rig.size(); ++i) {
    const CameraModel& a = c.rig.cameras[i].model;
    const CameraModel& b = dataset.rig.cameras[i].model;
    if (a.width != b.width || a.height != b.height)
      throw InputError(file, 0, "rig.cameras[" + std::to_string(i) + "].model",
                       "image size differs from the data set's");
  }
  dataset.rig = c.rig;
  dataset.colour_gamma = colour ? c.colour.gamma : std::vector<Vec3>{};
}

std::string rig_to_json_text(const Rig& rig) { return detail::to_json(rig).dump(); }

Rig rig_from_json_text(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error; out_of_range for 1e999
    throw IoError(file, std::string("rig is not valid JSON: ") + e.what());
  }
  return detail::rig_from_json(j, file, "rig");
}

}  // namespace evg::io

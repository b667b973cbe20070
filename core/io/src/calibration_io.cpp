#include "evg/io/calibration_io.hpp"

#include <fstream>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/read_limits.hpp"
#include "json_geometry.hpp"

namespace evg::io {
using detail::get;
using detail::json;

namespace {

constexpr const char* kFormat = "evgrid-calibration";

json parse_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open calibration file");
  check_json_file_size(path);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {  // parse_error; out_of_range for 1e999
    throw IoError(path, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace

void write_calibration(const std::string& path, const CalibrationFile& c) {
  const json j = {{"format", kFormat},
                  {"schema_version", kCalibrationSchemaVersion},
                  {"dataset", c.dataset},
                  {"method", c.method},
                  {"views", c.views},
                  {"observations", c.observations},
                  {"rms_per_round_px", c.rms_per_round_px},
                  {"rig", detail::to_json(c.rig)}};
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << j.dump(1) << "\n";
    if (!out.flush()) throw IoError(path, "write failed");
  });
}

CalibrationFile read_calibration(const std::string& path) {
  const json j = parse_file(path);
  if (!j.is_object()) throw InputError(path, 0, "", "must be a JSON object");
  if (get<std::string>(j, "format", path, "") != kFormat)
    throw InputError(path, 0, "format", std::string("is not '") + kFormat + "'");
  const int version = get<int>(j, "schema_version", path, "");
  if (version != kCalibrationSchemaVersion)
    throw InputError(path, 0, "schema_version",
                     std::to_string(version) + " is not supported (this build reads " +
                         std::to_string(kCalibrationSchemaVersion) + ")");
  CalibrationFile c;
  c.dataset = get<std::string>(j, "dataset", path, "");
  c.method = get<std::string>(j, "method", path, "");
  c.views = get<int>(j, "views", path, "");
  c.observations = get<int>(j, "observations", path, "");
  c.rms_per_round_px = get<std::vector<double>>(j, "rms_per_round_px", path, "");
  c.rig = detail::rig_from_json(get<json>(j, "rig", path, ""), path, "rig");
  for (const RigCamera& cam : c.rig.cameras) cam.model.validate(path + ": rig." + cam.name);
  return c;
}

void apply_calibration(Dataset& dataset, const CalibrationFile& c, const std::string& file) {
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

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"
#include "evg/io/dataset.hpp"
#include "evg/metrics/grid_score.hpp"
#include "evg/metrics/score_pictures.hpp"
#include "evg/viewer/viewer.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace evg::viewer {
namespace {

json vec3(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json grid_json(const GridSpec& s) {
  return {{"dims", {s.dims.x(), s.dims.y(), s.dims.z()}},
          {"cell_size", s.cell_size},
          {"origin", vec3(s.origin)}};
}

json verdicts_json() {
  json out = json::array();
  for (int v = 0; v < metrics::kVerdictCount; ++v) {
    const auto verdict = metrics::CellVerdict(v);
    const auto rgb = metrics::verdict_colour(verdict);
    out.push_back({{"code", v}, {"name", metrics::verdict_name(verdict)}, {"rgb", rgb}});
  }
  return out;
}

json bands_json() {
  json out = json::array();
  for (const auto& b : metrics::default_bands())
    out.push_back({{"name", b.name}, {"min_m", b.min_height_m}, {"max_m", b.max_height_m}});
  return out;
}

/// A path from dataset.json the page may link: relative and staying inside the data set.
bool stays_inside(const std::string& relative) {
  const fs::path p(relative);
  if (p.empty() || p.is_absolute()) return false;
  for (const auto& part : p)
    if (part == "..") return false;
  return true;
}

double yaw_of(const Pose& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

/// Stops (ground views grouped by stop, in stop order) and overhead views, with the images
/// the page shows for each; the images to copy are appended to `images`.
json views_json(const io::Dataset& d, std::vector<std::string>& images, ExportSummary& summary) {
  std::map<int, std::vector<const io::ViewRecord*>> by_stop;
  json overhead = json::array();
  auto view_json = [&](const io::ViewRecord& v) {
    json paths = json::array();
    for (const auto& rel : v.plain) {
      if (!stays_inside(rel)) {
        summary.notes.push_back("view " + v.id + ": image path " + rel +
                                " leaves the data set, left out");
        continue;
      }
      paths.push_back("dataset/" + rel);
      images.push_back(rel);
    }
    return json{{"id", v.id},
                {"heading_rad", v.heading_rad},
                {"yaw_rad", yaw_of(v.T_world_rig)},
                {"position", vec3(v.T_world_rig.translation())},
                {"images", paths}};
  };
  for (const auto& v : d.views) {
    if (v.kind == io::ViewKind::kGround)
      by_stop[v.stop].push_back(&v);
    else
      overhead.push_back(view_json(v));
  }
  json stops = json::array();
  for (const auto& [stop, views] : by_stop) {
    Vec3 mean = Vec3::Zero();
    json list = json::array();
    for (const auto* v : views) {
      mean += v->T_world_rig.translation();
      list.push_back(view_json(*v));
    }
    stops.push_back(
        {{"stop", stop}, {"position", vec3(mean / double(views.size()))}, {"views", list}});
  }
  summary.stops = stops.size();
  return {{"stops", stops}, {"overhead", overhead}};
}

/// Height of the rig's cameras above the floor, for the walk-through's eye [m].
double camera_height(const io::Dataset& d) {
  double sum = 0.0;
  int n = 0;
  for (const auto& v : d.views) {
    if (v.kind != io::ViewKind::kGround) continue;
    for (const auto& cam : d.rig.cameras) {
      sum += (v.T_world_rig * cam.T_rig_camera).translation().z() - d.floor_z;
      ++n;
    }
  }
  return n ? sum / n : 1.5;
}

void write_bytes(const std::string& path, const void* data, std::size_t size) {
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(static_cast<const char*>(data), std::streamsize(size));
    if (!out.flush()) throw IoError(path, "write failed");
  });
}

void copy_into(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  if (!ec) fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw IoError(to.string(), "cannot copy " + from.string() + ": " + ec.message());
}

/// The bundled page: every file of web_dir (a flat folder; index.html must be there).
void copy_page(const std::string& web_dir, const std::string& out) {
  if (!fs::is_regular_file(fs::path(web_dir) / "index.html"))
    throw IoError(web_dir,
                  "the viewer page is not built (no index.html): scripts/build builds it "
                  "with node and npm");
  for (const auto& entry : fs::directory_iterator(web_dir))
    if (entry.is_regular_file()) copy_into(entry.path(), fs::path(out) / entry.path().filename());
}

}  // namespace

ExportSummary export_viewer(const RunFiles& run, const std::string& out_dir,
                            const ExportOptions& options) {
  options.thresholds.validate();
  ExportSummary summary;
  json scene = {{"format", "evgrid-view"},
                {"schema_version", 1},
                {"run", fs::path(run.run_dir).filename().string()},
                {"thresholds",
                 {{"occupied", options.thresholds.occupied}, {"empty", options.thresholds.empty}}},
                {"bands", bands_json()},
                {"verdicts", verdicts_json()},
                {"floor_z", 0.0},
                {"grid", nullptr},
                {"cells", nullptr},
                {"stops", json::array()},
                {"overhead", json::array()},
                {"scores", nullptr}};
  std::vector<std::string> images;
  std::optional<io::Dataset> dataset;
  if (!run.dataset_dir.empty()) {
    dataset = io::read_dataset(run.dataset_dir);
    scene["name"] = dataset->name;
    scene["floor_z"] = dataset->floor_z;
    scene["grid"] = grid_json(dataset->grid);
    scene["camera_height_m"] = camera_height(*dataset);
    const json views = views_json(*dataset, images, summary);
    scene["stops"] = views["stops"];
    scene["overhead"] = views["overhead"];
  } else {
    summary.notes.push_back("no data set (dataset/dataset.json): no stops, images or truth");
  }

  std::vector<std::uint8_t> cell_bytes;
  if (!run.grid_path.empty()) {
    const DenseGrid<float> grid = io::read_grid_f32(run.grid_path);
    std::optional<io::SparseColours> colours;
    if (!run.colours_path.empty())
      colours = io::read_colours(run.colours_path);
    else
      summary.notes.push_back("no colour file beside the grid: cells coloured by height");
    std::optional<DenseGrid<std::uint8_t>> truth;
    if (!run.truth_path.empty()) {
      truth = io::read_grid_u8(run.truth_path);
      if (truth->spec() != grid.spec()) {
        summary.notes.push_back("the truth's grid differs from the map's: no truth colours");
        truth.reset();
      }
    } else {
      summary.notes.push_back("no truth (dataset/truth/occupancy.evg): no truth colours");
    }
    const ViewCells cells = collect_cells(grid, colours ? &*colours : nullptr,
                                          truth ? &*truth : nullptr, options.thresholds);
    cell_bytes = encode_cells(cells);
    const std::size_t n = cells.size();
    std::map<std::string, std::size_t> per_verdict;
    for (std::uint8_t f : cells.flags)
      if ((f & kVerdictMask) != kNoTruth)
        ++per_verdict[metrics::verdict_name(metrics::CellVerdict(f & kVerdictMask))];
    scene["grid"] = grid_json(grid.spec());
    scene["cells"] = {{"file", "cells.bin"},
                      {"count", n},
                      {"occupied", cells.occupied},
                      {"ijk_offset", 0},
                      {"rgb_offset", 6 * n},
                      {"flags_offset", 9 * n},
                      {"has_colour", colours.has_value()},
                      {"has_truth", truth.has_value()},
                      {"per_verdict", per_verdict}};
    summary.cells = n;
    summary.occupied = cells.occupied;
  } else {
    summary.notes.push_back("no grid (map.evg): stops and images only");
  }
  if (!run.scores_path.empty()) scene["scores"] = "scores.json";

  io::StagingDir staging(out_dir);
  const fs::path out(staging.path());
  copy_page(options.web_dir, staging.path());
  fs::create_directories(out / "data");
  const std::string text = scene.dump(1);
  write_bytes((out / "data" / "scene.json").string(), text.data(), text.size());
  if (!cell_bytes.empty() || !run.grid_path.empty())
    write_bytes((out / "data" / "cells.bin").string(), cell_bytes.data(), cell_bytes.size());
  if (!run.scores_path.empty()) copy_into(run.scores_path, out / "data" / "scores.json");
  if (options.copy_images)
    for (const auto& rel : images) {
      const fs::path from = fs::path(run.dataset_dir) / rel;
      if (fs::is_regular_file(from)) copy_into(from, out / "dataset" / rel);
    }
  summary.images = std::move(images);
  staging.commit();
  return summary;
}

}  // namespace evg::viewer

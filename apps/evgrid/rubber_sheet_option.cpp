#include "rubber_sheet_option.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "evg/core/error.hpp"
#include "evg/io/atomic_file.hpp"

namespace evg::app {

mapper::RubberSheetParams RubberSheetArgs::sheet_params() const {
  mapper::RubberSheetParams p = params;
  int x = 0, y = 0;
  char sep = 0, rest = 0;
  if (std::sscanf(cells.c_str(), "%d%c%d%c", &x, &sep, &y, &rest) != 3 || sep != 'x')
    throw InputError("", 0, "--rubber-sheet-cells",
                     "expected cells across x down, like 8x6, got '" + cells + "'");
  p.cells_x = x, p.cells_y = y;
  p.validate("--rubber-sheet-cells / --rubber-sheet-memory");
  return p;
}

void RubberSheetArgs::adjust(mapper::StereoParams& stereo) const {
  if (enabled() && !(fine_radius && fine_radius->count() > 0)) stereo.fine_radius_px = 1;
}

void add_rubber_sheet_options(CLI::App& sub, RubberSheetArgs& a) {
  sub.add_flag("--rubber-sheet", a.on,
               "correct each camera's rectification by the field the fine search learns over "
               "the run (views in order), and search 1 px about it unless --fine-radius is given");
  sub.add_option("--rubber-sheet-out", a.out,
                 "write the learned field per camera and its history (JSON; implies "
                 "--rubber-sheet)");
  sub.add_option("--rubber-sheet-cells", a.cells, "field cells across x down")
      ->capture_default_str();
  sub.add_option("--rubber-sheet-memory", a.params.memory,
                 "weight the earlier views keep per view (1: the plain mean over the run)")
      ->capture_default_str();
}

void RubberSheetHistory::record(const mapper::RubberSheet& sheet, const std::string& view_id) {
  Entry e;
  e.view_id = view_id;
  e.samples = sheet.last_samples();
  for (const auto& f : sheet.fields()) e.offsets.push_back(f.offset);
  entries.push_back(std::move(e));
}

namespace {

nlohmann::json vec2_list(const std::vector<Vec2>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (const Vec2& p : v)
    out.push_back({std::round(p.x() * 1e4) / 1e4, std::round(p.y() * 1e4) / 1e4});
  return out;
}

}  // namespace

void write_rubber_sheet(const std::string& path, const std::string& dataset,
                        const mapper::RubberSheet& sheet, const RubberSheetHistory& history,
                        const Rig& rig) {
  using nlohmann::json;
  json cameras = json::array();
  for (const mapper::RubberSheetField& f : sheet.fields()) {
    std::vector<Vec2> centres;
    for (int y = 0; y < f.cells_y; ++y)
      for (int x = 0; x < f.cells_x; ++x) centres.push_back(f.cell_centre(x, y));
    json support = json::array();
    for (double s : f.support) support.push_back(std::round(s * 10) / 10);
    cameras.push_back({{"camera", f.camera},
                       {"name", rig.cameras.at(std::size_t(f.camera)).name},
                       {"width", f.width},
                       {"height", f.height},
                       {"cells", {f.cells_x, f.cells_y}},
                       {"centres_px", vec2_list(centres)},
                       {"offsets_px", vec2_list(f.offset)},
                       {"support", support}});
  }
  json hist = json::array();
  for (const auto& e : history.entries) {
    json offsets = json::array();
    for (const auto& o : e.offsets) offsets.push_back(vec2_list(o));
    hist.push_back({{"view", e.view_id}, {"samples", e.samples}, {"offsets_px", offsets}});
  }
  const json j = {{"format", "evgrid-rubber-sheet"},
                  {"dataset", dataset},
                  {"reference_camera", sheet.cameras().front()},
                  {"views", sheet.views()},
                  {"samples", sheet.total_samples()},
                  {"cameras", cameras},
                  {"history", hist}};
  io::write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp);
    out << j.dump() << "\n";
    if (!out.flush()) throw IoError(path, "write failed");
  });
}

void print_rubber_sheet(const mapper::RubberSheet& sheet, const Rig& rig) {
  std::printf("rubber sheet from %d views (%ld samples), against %s:\n", sheet.views(),
              sheet.total_samples(),
              rig.cameras.at(std::size_t(sheet.cameras().front())).name.c_str());
  for (std::size_t s = 1; s < sheet.fields().size(); ++s) {
    const auto& f = sheet.fields()[s];
    Vec2 mean(0, 0);
    double largest = 0;
    for (const Vec2& o : f.offset) mean += o, largest = std::max(largest, o.norm());
    mean /= double(f.offset.size());
    std::printf("  %-8s mean offset (%+.2f, %+.2f) px, largest %.2f px\n",
                rig.cameras.at(std::size_t(f.camera)).name.c_str(), mean.x(), mean.y(), largest);
  }
}

}  // namespace evg::app

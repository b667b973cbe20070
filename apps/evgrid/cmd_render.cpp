// evgrid render: panoramas, runthroughs and the plan view of a grid, coloured from a data set's
// plain images (or from the grid's colour companion file).
#include <cstdio>
#include <memory>

#include "calibration_option.hpp"
#include "command.hpp"
#include "evg/colour/colour.hpp"
#include "evg/core/error.hpp"
#include "evg/io/grid_io.hpp"
#include "evg/io/image_io.hpp"
#include "evg/io/staged_output.hpp"
#include "evg/map/map_builder.hpp"
#include "evg/views/panorama.hpp"
#include "evg/views/plan_view.hpp"
#include "output_guard.hpp"
#include "terminal.hpp"

namespace evg::app {
namespace {

struct RenderArgs {
  std::string grid_path, dataset_dir, colours_path, colours_out, views, plan_out, runthrough_dir;
  std::string calibration;
  std::string out_dir = ".";
  std::vector<std::string> panoramas;
  std::vector<std::string> heights{"mouse", "knee", "eye"};
  float threshold = kOccupiedAbove;
  bool no_overhead = false;
  bool no_training_camera = false;
  bool no_colour_correction = false;
  int stride = 1, between = 1, width = 720, height = 300;
  double fps = 4.0;
};

io::SparseColours colours_for(const RenderArgs& a, const DenseGrid<float>& grid) {
  if (a.dataset_dir.empty()) {
    const std::string path =
        a.colours_path.empty() ? io::colour_companion_path(a.grid_path) : a.colours_path;
    std::fprintf(stderr, "colours from %s\n", path.c_str());
    return io::read_colours(path);
  }
  const io::Dataset ds =
      read_dataset_calibrated(a.dataset_dir, a.calibration, !a.no_colour_correction);
  mapper::ColourSourceSelection sel;
  sel.include_overhead = !a.no_overhead;
  sel.include_training = !a.no_training_camera;
  if (!a.views.empty())
    for (std::size_t v : mapper::parse_view_list(ds, a.views))
      sel.view_ids.push_back(ds.views[v].id);
  const auto sources = mapper::load_colour_sources(ds, sel, progress_printer());
  mapper::ColourOptions o;
  o.opaque_above = a.threshold;
  o.pixel_stride = a.stride;
  const mapper::CellColours cc = mapper::project_colours(grid, sources, o, progress_printer());
  const mapper::ColourScore s = mapper::score_colours(cc);
  std::printf("colour variance %.2f grey^2 over %zu cells (%zu painted, %.1f%% of rays hit)\n",
              s.mean_variance, s.cells_scored, s.cells_painted, 100.0 * s.hit_fraction);
  io::SparseColours sparse = mapper::to_sparse_colours(cc);
  if (!a.colours_out.empty()) {
    io::write_colours(a.colours_out, sparse);
    std::printf("wrote %s\n", a.colours_out.c_str());
  }
  return sparse;
}

double height_of(const std::string& name, const mapper::ViewHeights& h) {
  if (name == "mouse") return h.mouse_m;
  if (name == "knee") return h.knee_m;
  if (name == "eye") return h.eye_m;
  try {
    return std::stod(name);
  } catch (const std::exception&) {
    throw InputError("", 0, "--heights", "'" + name + "' is not mouse, knee, eye or metres");
  }
}

std::string panorama_path(const RenderArgs& a, std::size_t i) {
  return a.out_dir + "/panorama_" + std::to_string(i) + ".png";
}

void run_render(const RenderArgs& a) {
  std::vector<NamedPath> outputs{
      {"--colours-out", a.colours_out}, {"--runthrough", a.runthrough_dir}, {"--plan", a.plan_out}};
  for (std::size_t i = 0; i < a.panoramas.size(); ++i)  // --out-dir holds them beside others
    outputs.push_back({"--out-dir", panorama_path(a, i)});
  refuse_outputs_over_inputs(outputs, {{"grid", a.grid_path},
                                       {"--dataset", a.dataset_dir},
                                       {"--calibration", a.calibration},
                                       {"--colours", a.colours_path}});
  // The runthrough's frames are counted (and refused beyond the limit) before any work.
  std::vector<std::vector<mapper::Standpoint>> runthroughs;
  if (!a.runthrough_dir.empty()) {
    if (a.dataset_dir.empty())
      throw InputError("", 0, "--runthrough", "needs --dataset for the traverse");
    const io::Dataset ds =
        read_dataset_calibrated(a.dataset_dir, a.calibration, !a.no_colour_correction);
    for (const std::string& name : a.heights)
      runthroughs.push_back(mapper::traverse_standpoints(ds, height_of(name, {}), a.between));
  }
  const DenseGrid<float> grid = io::read_grid_f32(a.grid_path);
  const io::SparseColours colours = colours_for(a, grid);
  const mapper::ColouredGrid coloured(grid, colours, a.threshold);
  mapper::PanoramaOptions po;
  po.width = a.width;
  po.height = a.height;
  po.validate();
  if (!a.panoramas.empty()) io::make_output_directories(a.out_dir);
  for (std::size_t i = 0; i < a.panoramas.size(); ++i) {
    const mapper::Standpoint at = mapper::parse_standpoint(a.panoramas[i], "--panorama");
    const std::string out = panorama_path(a, i);
    io::write_png(out, mapper::render_panorama(coloured, at, po));
    std::printf("wrote %s (%s)\n", out.c_str(), a.panoramas[i].c_str());
  }
  if (!a.runthrough_dir.empty()) {
    io::make_output_directories(a.runthrough_dir);
    for (std::size_t h = 0; h < a.heights.size(); ++h) {
      const std::string& name = a.heights[h];
      const auto r = mapper::write_runthrough(
          coloured, runthroughs[h], po, a.runthrough_dir + "/" + name, a.fps, progress_printer());
      std::printf("wrote %zu frames and %s\n", r.frames.size(), r.gif.c_str());
    }
  }
  if (!a.plan_out.empty()) {
    io::write_png(a.plan_out, mapper::render_plan_view(coloured));
    std::printf("wrote %s\n", a.plan_out.c_str());
  }
}

void setup(CLI::App& sub) {
  auto a = std::make_shared<RenderArgs>();
  sub.add_option("grid", a->grid_path, "evidence grid (.evg, float log-odds)")->required();
  sub.add_option("--dataset", a->dataset_dir, "colour from this data set's plain images");
  add_calibration_option(sub, a->calibration, a->no_colour_correction);
  sub.add_option("--views", a->views, "ground views to colour from (default: all)");
  sub.add_flag("--no-overhead", a->no_overhead, "do not colour from the overhead views");
  sub.add_flag("--no-training-camera", a->no_training_camera,
               "do not colour from the training camera's views");
  sub.add_option("--colours", a->colours_path, "colour file (default: GRID's .colour.evc)");
  sub.add_option("--colours-out", a->colours_out, "write the projected colours here");
  sub.add_option("--threshold", a->threshold, "log-odds above which a cell is opaque");
  sub.add_option("--stride", a->stride, "colour from every n-th pixel");
  sub.add_option("--panorama", a->panoramas, "x,y,z,yaw (m, degrees); repeatable");
  sub.add_option("--out-dir", a->out_dir, "where panorama_<n>.png go");
  sub.add_option("--size", a->width, "panorama width [px]");
  sub.add_option("--panorama-height", a->height, "panorama height [px]");
  sub.add_option("--runthrough", a->runthrough_dir, "frames and GIFs along the traverse");
  sub.add_option("--heights", a->heights, "runthrough heights: mouse, knee, eye or metres");
  sub.add_option("--between", a->between, "interpolated frames between stops");
  sub.add_option("--fps", a->fps, "GIF frames per second");
  sub.add_option("--plan", a->plan_out, "plan view PNG");
  sub.callback([a] { run_render(*a); });
}

const RegisterCommand registered{
    {"render", "panoramas, runthroughs and plan views of a grid", setup}};

}  // namespace
}  // namespace evg::app

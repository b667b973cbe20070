// evgrid export: an evidence grid as a coloured PLY point cloud, an OctoMap .bt file and a
// plan-view PNG, its cells classified by the Two Thresholds.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/export/export.hpp"
#include "evg/io/grid_io.hpp"
#include "output_guard.hpp"
#include "terminal.hpp"
#include "threshold_options.hpp"

namespace evg::app {
namespace {

struct ExportArgs {
  std::string grid_path, ply, bt, plan, colours;
  mapper::ExportOptions options;
  bool no_free = false;
};

void run_export(ExportArgs a) {
  refuse_outputs_over_inputs({{"--ply", a.ply}, {"--bt", a.bt}, {"--plan", a.plan}},
                             {{"grid", a.grid_path}, {"--colours", a.colours}});
  if (a.ply.empty() && a.bt.empty() && a.plan.empty())
    throw InputError("", 0, "--ply/--bt/--plan", "name at least one output");
  a.options.bt_free_cells = !a.no_free;
  a.options.validate();
  const DenseGrid<float> grid = io::read_grid_f32(a.grid_path);
  if (!a.ply.empty()) {
    const std::string companion =
        a.colours.empty() ? mapper::colour_companion_path(a.grid_path) : a.colours;
    std::unique_ptr<io::SparseColours> colours;
    if (std::filesystem::exists(companion))
      colours = std::make_unique<io::SparseColours>(io::read_colours(companion));
    const std::size_t n = mapper::write_ply(a.ply, grid, colours.get(), a.options);
    std::printf("wrote %s: %zu occupied cells, colours %s\n", a.ply.c_str(), n,
                colours ? companion.c_str() : "by height");
  }
  if (!a.bt.empty()) {
    const std::size_t n = mapper::write_octomap_bt(a.bt, grid, a.options);
    std::printf("wrote %s: %zu occupied cells%s\n", a.bt.c_str(), n,
                a.options.bt_free_cells ? " and the empty ones as free" : "");
  }
  if (!a.plan.empty()) {
    mapper::write_plan_png(a.plan, grid, a.options);
    std::printf("wrote %s: occupied by height of the top cell, empty light, unknown dark\n",
                a.plan.c_str());
  }
}

const RegisterCommand kExport{
    {"export", "Export a grid as coloured PLY, OctoMap .bt and a plan-view PNG", [](CLI::App& sub) {
       auto a = std::make_shared<ExportArgs>();
       sub.add_option("grid", a->grid_path, "evidence grid (.evg)")->required();
       sub.add_option("--ply", a->ply, "occupied cells as a binary PLY point cloud");
       sub.add_option("--bt", a->bt, "OctoMap binary tree (.bt)");
       sub.add_option("--plan", a->plan, "plan-view PNG");
       sub.add_option("--colours", a->colours, "colour file (default: GRID's .colour.evc)");
       add_threshold_options(sub, a->options.thresholds);
       sub.add_option("--floor-z", a->options.floor_z, "height colours start here [m]")
           ->default_val(0.0);
       sub.add_flag("--no-free", a->no_free, "leave empty cells out of the .bt file");
       sub.callback([a] { run_export(*a); });
     }}};

}  // namespace
}  // namespace evg::app

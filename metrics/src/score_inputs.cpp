#include "evg/metrics/score_inputs.hpp"

#include <algorithm>
#include <filesystem>

#include "evg/core/error.hpp"
#include "evg/io/dataset.hpp"
#include "spec_text.hpp"

namespace evg::metrics {
namespace {

using detail::describe;

void require_same_shape(const GridSpec& want, const std::string& want_what, const GridSpec& got,
                        const std::string& got_what) {
  if (want != got)
    throw ShapeError(got_what + " (" + describe(got) + ") does not match " + want_what + " (" +
                     describe(want) + ")");
}

}  // namespace

ScoreInputs load_score_inputs(const std::string& grid_path, const std::string& dataset_dir,
                              const Thresholds& thresholds, const ProgressFn& progress) {
  thresholds.validate();
  const auto report = [&](std::size_t done) {
    if (progress) progress("load", done, 3);
  };
  ScoreInputs in;
  in.grid_path = grid_path;
  in.dataset_dir = dataset_dir;
  const io::Dataset dataset = io::read_dataset(dataset_dir);
  const io::DatasetTruth truth = io::read_truth(dataset_dir);
  in.floor_z = dataset.floor_z;
  in.rig_height_m = rig_height_above_floor(dataset);
  const std::string truth_path = dataset.path(truth.occupancy);
  // Shapes first, from the headers, before reading hundreds of MiB.
  require_same_shape(dataset.grid, "the data set grid of " + dataset_dir,
                     io::read_grid_info(truth_path).spec, "the truth " + truth_path);
  require_same_shape(dataset.grid, "the data set grid of " + dataset_dir,
                     io::read_grid_info(grid_path).spec, "the grid " + grid_path);
  in.truth = io::read_grid_u8(truth_path);
  report(1);
  in.classes = classify(io::read_grid_f32(grid_path), thresholds);
  report(2);
  const std::string colour_path = colour_companion_path(grid_path);
  if (std::filesystem::exists(colour_path)) {
    in.grid_colours = io::read_colours(colour_path);
    require_same_shape(dataset.grid, "the grid", in.grid_colours->spec,
                       "the colours " + colour_path);
    if (truth.albedo.empty())
      throw IoError(dataset_dir + "/truth/truth.json",
                    "the grid carries colour but the truth names no albedo file");
    const std::string albedo_path = dataset.path(truth.albedo);
    in.albedo = io::read_colours(albedo_path);
    require_same_shape(dataset.grid, "the grid", in.albedo->spec, "the albedo " + albedo_path);
  }
  report(3);
  return in;
}

std::optional<double> rig_height_above_floor(const io::Dataset& dataset) {
  std::vector<double> heights;
  for (const io::ViewRecord& v : dataset.views)
    if (v.kind == io::ViewKind::kGround)
      heights.push_back(v.T_world_rig.translation().z() - dataset.floor_z);
  if (heights.empty()) return std::nullopt;
  const auto mid = heights.begin() + std::ptrdiff_t(heights.size() / 2);
  std::nth_element(heights.begin(), mid, heights.end());
  return *mid;
}

ColourScore score_colours(const DenseGrid<std::uint8_t>& classes,
                          const DenseGrid<std::uint8_t>& truth,
                          const io::SparseColours& grid_colours, const io::SparseColours& albedo) {
  if (classes.spec() != truth.spec() || grid_colours.spec != classes.spec() ||
      albedo.spec != classes.spec())
    throw ShapeError("colour scoring: the grid, truth and colour files differ in shape");
  const auto correct = [&](std::uint32_t n) {
    return classes[n] == std::uint8_t(CellClass::kOccupied) &&
           (truth[n] & (kTruthOccupied | kTruthObserved)) == (kTruthOccupied | kTruthObserved);
  };
  ColourScore s;
  std::array<std::uint64_t, 3> abs_sum{}, sq_sum{};
  std::size_t g = 0, a = 0;
  const auto& gc = grid_colours.cells;
  const auto& ac = albedo.cells;
  // Both lists are sorted by cell index: one merge walk.
  while (g < gc.size() || a < ac.size()) {
    const std::uint32_t n =
        std::min(g < gc.size() ? gc[g] : UINT32_MAX, a < ac.size() ? ac[a] : UINT32_MAX);
    const bool has_grid = g < gc.size() && gc[g] == n, has_albedo = a < ac.size() && ac[a] == n;
    if (correct(n)) {
      if (has_grid && has_albedo) {
        ++s.compared;
        for (int ch = 0; ch < 3; ++ch) {
          const int d = int(grid_colours.rgb[g][ch]) - int(albedo.rgb[a][ch]);
          abs_sum[ch] += std::uint64_t(std::abs(d));
          sq_sum[ch] += std::uint64_t(d * d);
        }
      } else if (has_albedo) {
        ++s.without_colour;
      } else {
        ++s.without_albedo;
      }
    }
    g += has_grid;
    a += has_albedo;
  }
  if (s.compared == 0) return s;
  std::array<double, 3> mean_abs{}, rms{};
  double all_abs = 0, all_sq = 0;
  for (int ch = 0; ch < 3; ++ch) {
    mean_abs[ch] = double(abs_sum[ch]) / double(s.compared);
    rms[ch] = std::sqrt(double(sq_sum[ch]) / double(s.compared));
    all_abs += double(abs_sum[ch]);
    all_sq += double(sq_sum[ch]);
  }
  s.mean_abs_rgb = mean_abs;
  s.rms_rgb = rms;
  s.mean_abs = all_abs / (3.0 * double(s.compared));
  s.rms = std::sqrt(all_sq / (3.0 * double(s.compared)));
  return s;
}

GridScore score(const ScoreInputs& in, const ScoreParams& params, const ProgressFn& progress) {
  GridScore s = score_classes(in.classes, in.truth, in.floor_z, params, progress);
  if (in.grid_colours && in.albedo)
    s.colour = score_colours(in.classes, in.truth, *in.grid_colours, *in.albedo);
  if (params.robot)
    s.traversable = score_traversable(in.classes, in.truth, in.floor_z, *params.robot);
  s.grid_path = in.grid_path;
  s.dataset_dir = in.dataset_dir;
  return s;
}

}  // namespace evg::metrics

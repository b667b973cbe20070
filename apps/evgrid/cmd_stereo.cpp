// evgrid stereo: range the chosen views of a data set with the trinocular front end and write
// features, match curves and best ranges to a ranges file (docs/stereo.md).
#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include "calibration_option.hpp"
#include "command.hpp"
#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "evg/io/ranges_io.hpp"
#include "evg/map/map_builder.hpp"
#include "evg/stereo/stereo.hpp"
#include "output_guard.hpp"
#include "rubber_sheet_option.hpp"
#include "terminal.hpp"

namespace evg::app {
namespace {

struct StereoArgs {
  std::string dataset_dir, out, views, sectors_png, cameras, calibration;
  mapper::StereoParams params;
  bool no_fine = false, no_mean = false, square = false, mono = false;
  bool no_colour_correction = false;
  RubberSheetArgs sheet;
};

std::vector<int> parse_cameras(const std::string& list) {
  std::vector<int> cams;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      cams.push_back(std::stoi(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("", 0, "--cameras", "expected camera indices like 0,1, got '" + list + "'");
    }
  }
  return cams;
}

mapper::StereoParams params_from(const StereoArgs& a) {
  mapper::StereoParams p = a.params;
  if (a.no_fine) p.fine_radius_px = 0;
  if (a.no_mean) p.mean_clip = 0;
  if (a.square) p.round_window = false;
  if (a.mono) p.colour = false;
  if (!a.cameras.empty()) p.cameras = parse_cameras(a.cameras);
  a.sheet.adjust(p);
  p.validate("evgrid stereo");
  return p;
}

void write_sector_picture(const mapper::StereoRanger& ranger, const io::Dataset& dataset,
                          std::size_t view, const std::string& path) {
  const auto raw = mapper::read_textured_images(dataset, view, ranger.cameras());
  std::vector<ImageU8> rectified;
  for (int cam : ranger.cameras())
    rectified.push_back(ranger.rectifier().rectify_u8(cam, raw[cam]));
  io::write_png(path, mapper::sector_picture(ranger.sectors(), rectified));
  std::fprintf(stderr, "wrote the interest-camera assignment to %s\n", path.c_str());
}

void run_stereo(const StereoArgs& a) {
  refuse_outputs_over_inputs(
      {{"--out", a.out}, {"--sectors", a.sectors_png}, {"--rubber-sheet-out", a.sheet.out}},
      {{"dataset", a.dataset_dir}, {"--calibration", a.calibration}});
  const io::Dataset dataset =
      read_dataset_calibrated(a.dataset_dir, a.calibration, !a.no_colour_correction);
  const mapper::StereoParams params = params_from(a);
  const std::vector<std::size_t> views = a.views.empty()
                                             ? mapper::ground_views(dataset)
                                             : mapper::parse_ground_view_list(dataset, a.views);
  if (views.empty()) throw InputError(a.dataset_dir, 0, "views", "no views to range");
  const mapper::StereoRanger ranger(dataset.rig, params);
  if (!a.sectors_png.empty()) write_sector_picture(ranger, dataset, views.front(), a.sectors_png);
  io::RangesFile file;
  file.dataset = a.dataset_dir;
  file.max_range_m = params.max_range_m;
  file.cameras = ranger.cameras();
  file.rig = dataset.rig;
  const ProgressFn progress = progress_printer();
  std::size_t features = 0, hypotheses = 0;
  // Views in run order: with the rubber sheet each is ranged with the field of those before
  // it (the parallelism is inside a view, so nothing waits).
  std::unique_ptr<mapper::RubberSheet> sheet;
  if (a.sheet.enabled())
    sheet = std::make_unique<mapper::RubberSheet>(ranger.make_rubber_sheet(a.sheet.sheet_params()));
  RubberSheetHistory history;
  double seconds = 0;
  for (std::size_t n = 0; n < views.size(); ++n) {
    const auto start = std::chrono::steady_clock::now();
    file.views.push_back(sheet ? ranger.range_view(dataset, views[n], *sheet)
                               : ranger.range_view(dataset, views[n]));
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (sheet) history.record(*sheet, file.views.back().view_id);
    for (const auto& f : file.views.back().features) hypotheses += f.ranges.size();
    features += file.views.back().features.size();
    progress("stereo views", n + 1, views.size());
  }
  io::write_ranges(a.out, file);
  if (sheet && !a.sheet.out.empty())
    write_rubber_sheet(a.sheet.out, a.dataset_dir, *sheet, history, dataset.rig);
  std::printf("views %zu, features %zu (%.0f per view), hypotheses per feature %.1f\n",
              views.size(), features, double(features) / views.size(),
              features ? double(hypotheses) / features : 0.0);
  std::printf("stereo %.2f s (%.3f s per view, images read included), fine radius %d px\n", seconds,
              seconds / views.size(), params.fine_radius_px);
  if (sheet) print_rubber_sheet(*sheet, dataset.rig);
  std::printf("wrote %s\n", a.out.c_str());
  if (sheet && !a.sheet.out.empty()) std::printf("wrote %s\n", a.sheet.out.c_str());
}

void add_params(CLI::App& sub, StereoArgs& a) {
  mapper::StereoParams& p = a.params;
  sub.add_option("--max-features", p.max_features, "features per view")->capture_default_str();
  sub.add_option("--variance-radius", p.variance_radius_px, "colour variance over a (2r+1)^2 box")
      ->capture_default_str();
  sub.add_option("--nms-radius", p.nms_radius_px, "a feature is the maximum of its (2r+1)^2 box")
      ->capture_default_str();
  sub.add_option("--min-variance", p.min_variance, "weakest feature [grey levels^2]")
      ->capture_default_str();
  sub.add_option("--spread-cell", p.spread_cell_px,
                 "take maxima round-robin over cells of this size [px]; 0: strongest overall")
      ->capture_default_str();
  sub.add_option("--window-area", p.window_area_px, "match window area [px]")
      ->capture_default_str();
  a.sheet.fine_radius = sub.add_option("--fine-radius", p.fine_radius_px, "fine search radius [px]")
                            ->capture_default_str();
  sub.add_option("--fine-penalty", p.fine_penalty, "cost per px^2 of fine offset [grey^2]")
      ->capture_default_str();
  sub.add_option("--mean-clip", p.mean_clip, "clip of the mean difference [grey levels]")
      ->capture_default_str();
  sub.add_option("--min-range", p.min_range_m, "nearest hypothesis [m]")->capture_default_str();
  sub.add_option("--max-range", p.max_range_m, "farthest hypothesis [m]")->capture_default_str();
  sub.add_option("--voxel", p.voxel_m, "smallest hypothesis step [m]")->capture_default_str();
  sub.add_option("--cameras", a.cameras, "rig cameras to use, e.g. 0,1 (default: all)");
  sub.add_flag("--no-fine-search", a.no_fine, "ablation: nominal track only");
  sub.add_flag("--no-mean-term", a.no_mean, "ablation: plain SSD");
  sub.add_flag("--square-window", a.square, "ablation: square windows");
  sub.add_flag("--mono", a.mono, "ablation: match grey images");
}

const RegisterCommand kStereo{
    {"stereo", "Range a data set's views with trinocular stereo (features and match curves)",
     [](CLI::App& sub) {
       auto a = std::make_shared<StereoArgs>();
       sub.add_option("dataset", a->dataset_dir, "data set directory")->required();
       sub.add_option("--out", a->out, "ranges file to write (.evr)")->required();
       sub.add_option("--views", a->views,
                      "views: indices, ranges a-b or ids (default: all ground views)");
       add_calibration_option(sub, a->calibration, a->no_colour_correction);
       sub.add_option("--sectors", a->sectors_png,
                      "write a PNG of the interest-camera assignment over the first view");
       add_params(sub, *a);
       add_rubber_sheet_options(sub, a->sheet);
       sub.callback([a] { run_stereo(*a); });
     }}};

}  // namespace
}  // namespace evg::app

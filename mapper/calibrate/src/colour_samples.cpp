// Colour samples: wall points every camera sees, found by the textured images' ranges, and the
// plain images' smooth patch means there (docs/calibration.md, "Colour").
#include <algorithm>
#include <cmath>

#include "evg/calibrate/colour_calibration.hpp"
#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "evg/stereo/stereo.hpp"
#include "pick_views.hpp"

namespace evg::mapper {
namespace {

/// Best cost at most this x the best cost more than three hypotheses away: a range worth using.
constexpr double kDistinctRatio = 0.7;

struct Patch {
  std::array<double, 3> mean{0, 0, 0};  ///< over the inner patch [grey levels]
  double max_std = 0;                   ///< largest channel std over the wider patch [grey]
};

/// Statistics of the patches around `centre`; false where the wider one leaves the image.
bool patch_at(const ImageU8& image, const Vec2& centre, int radius, int wide, Patch& out) {
  const int cx = int(std::lround(centre.x())), cy = int(std::lround(centre.y()));
  if (cx - wide < 0 || cy - wide < 0 || cx + wide >= image.width || cy + wide >= image.height)
    return false;
  std::array<double, 3> sum{0, 0, 0}, sum2{0, 0, 0}, inner{0, 0, 0};
  for (int y = cy - wide; y <= cy + wide; ++y)
    for (int x = cx - wide; x <= cx + wide; ++x) {
      const bool in = std::abs(x - cx) <= radius && std::abs(y - cy) <= radius;
      for (int c = 0; c < 3; ++c) {
        const double v = image.at(x, y, c);
        sum[c] += v;
        sum2[c] += v * v;
        if (in) inner[c] += v;
      }
    }
  const double n_wide = double((2 * wide + 1) * (2 * wide + 1));
  const double n_inner = double((2 * radius + 1) * (2 * radius + 1));
  out.max_std = 0;
  for (int c = 0; c < 3; ++c) {
    const double mean = sum[c] / n_wide;
    out.max_std = std::max(out.max_std, std::sqrt(std::max(0.0, sum2[c] / n_wide - mean * mean)));
    out.mean[c] = inner[c] / n_inner;
  }
  return true;
}

}  // namespace

void ColourCalibrationParams::validate(const std::string& where) const {
  auto bad = [&](const char* key, const std::string& why) { throw InputError(where, 0, key, why); };
  if (views < 1 || views > 100000) bad("views", "must be in 1..100000");
  if (reference_camera < 0) bad("reference_camera", "must be a camera of the rig");
  if (patch_radius_px < 0 || patch_radius_px > 20) bad("patch_radius_px", "must be in 0..20");
  if (edge_margin_px < 0 || edge_margin_px > 20) bad("edge_margin_px", "must be in 0..20");
  if (!(max_patch_std_grey > 0 && std::isfinite(max_patch_std_grey)))
    bad("max_patch_std_grey", "must be positive");
  if (!(saturation_grey >= 0 && saturation_grey < 127)) bad("saturation_grey", "must be in 0..127");
  if (!(outlier_sigmas > 0 && std::isfinite(outlier_sigmas)))
    bad("outlier_sigmas", "must be positive");
  if (min_samples < 1) bad("min_samples", "must be positive");
  stereo.validate(where + ".stereo");
}

void add_colour_samples(const Rig& rig, const std::vector<ImageU8>& plain,
                        const std::vector<RangedFeature>& features, const Pose& T_world_rig,
                        const ColourCalibrationParams& params, ColourSamples& samples) {
  const std::size_t n = rig.size();
  const auto ref = std::size_t(params.reference_camera);
  if (plain.size() != n || samples.size() != n || ref >= n)
    throw ShapeError("add_colour_samples: images, samples and the reference must fit a rig of " +
                     std::to_string(n) + " cameras");
  for (const ImageU8& image : plain)
    if (image.channels != 3) throw ShapeError("add_colour_samples: plain images must be RGB");
  std::vector<Pose> T_camera_world;
  for (std::size_t c = 0; c < n; ++c)
    T_camera_world.push_back(rig.T_world_camera(T_world_rig, c).inverse());
  const double low = params.saturation_grey, high = 255.0 - params.saturation_grey;
  const int wide = params.patch_radius_px + params.edge_margin_px;
  std::vector<Patch> patches(n);
  for (const RangedFeature& f : features) {
    if (f.best < 0 || f.costs[f.best] > kDistinctRatio * runner_up_cost(f, 3)) continue;
    const Vec3 p_world = f.origin_world + double(f.best_range()) * f.direction_world;
    bool usable = true;
    for (std::size_t c = 0; c < n && usable; ++c) {
      const auto pixel = rig.cameras[c].model.project(T_camera_world[c] * p_world);
      usable = pixel && patch_at(plain[c], *pixel, params.patch_radius_px, wide, patches[c]) &&
               patches[c].max_std <= params.max_patch_std_grey;
    }
    if (!usable) continue;
    for (int ch = 0; ch < 3; ++ch) {
      const double r = patches[ref].mean[ch];
      if (r < low || r > high) continue;
      for (std::size_t c = 0; c < n; ++c) {
        const double o = patches[c].mean[ch];
        if (c == ref || o < low || o > high) continue;
        samples[c][std::size_t(ch)].push_back({float(r / 255.0), float(o / 255.0)});
      }
    }
  }
}

ColourFit calibrate_colour(const io::Dataset& dataset, const Rig& rig,
                           const ColourCalibrationParams& params, const ProgressFn& progress) {
  params.validate();
  if (std::size_t(params.reference_camera) >= rig.size())
    throw InputError("colour calibration", 0, "reference_camera",
                     std::to_string(params.reference_camera) + " is not a camera of the rig");
  // The fit needs the images as the cameras made them: nothing corrected on reading.
  io::Dataset raw = dataset;
  raw.colour_gamma.clear();
  const auto views = detail::pick_views(raw, params.views, true);
  const StereoRanger ranger(rig, params.stereo);
  ColourSamples samples(rig.size());
  for (std::size_t k = 0; k < views.size(); ++k) {
    const io::ViewRecord& v = raw.views[views[k]];
    const ViewRanges ranges = ranger.range_view(raw, views[k]);
    std::vector<ImageU8> plain(rig.size());
    for (std::size_t c = 0; c < rig.size(); ++c) {
      const CameraModel& m = rig.cameras[c].model;
      plain[c] =
          io::read_camera_image(raw.path(v.plain[c]), v.id, rig.cameras[c].name, m.width, m.height);
    }
    add_colour_samples(rig, plain, ranges.features, v.T_world_rig, params, samples);
    if (progress) progress("colour samples", k + 1, views.size());
  }
  ColourFit out;
  out.calibration = fit_colour_gammas(samples, params, &out.samples);
  out.calibration.views = int(views.size());
  return out;
}

}  // namespace evg::mapper

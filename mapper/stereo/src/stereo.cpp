#include "evg/stereo/stereo.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "evg/core/colour_gamma.hpp"
#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "matcher_kernel.hpp"

namespace evg::mapper {
namespace {

std::vector<int> used_cameras(const Rig& rig, const StereoParams& params) {
  std::vector<int> cams = params.cameras;
  if (cams.empty())
    for (int i = 0; i < int(rig.size()); ++i) cams.push_back(i);
  for (int c : cams)
    if (c < 0 || c >= int(rig.size()))
      throw InputError(
          "stereo", 0, "cameras",
          "camera " + std::to_string(c) + " is not in the rig of " + std::to_string(rig.size()));
  if (cams.size() < 2) throw InputError("stereo", 0, "cameras", "stereo needs two or more cameras");
  return cams;
}

// Rounds to the matcher's fixed-point resolution (1/16 grey level), so that the fast matcher's
// integer SSD is exact on the very images the reference matcher and the means read.
void quantise(MatchImage& image) {
  const std::size_t rows = std::size_t(image.height + 2 * image.border), stride = image.stride();
  tbb::parallel_for(std::size_t(0), rows, [&](std::size_t row) {
    float* v = image.data.data() + row * stride;
    for (std::size_t i = 0; i < stride; ++i)
      v[i] = std::round(v[i] * kFixedPerGrey) * (1.0f / kFixedPerGrey);
  });
}

// The view ready to match; the window means only where asked (self-calibration reads them,
// the fast matcher has its own).
MatchView prepare_view(const StereoRanger& ranger, const std::vector<ImageU8>& raw,
                       const Pose& T_world_rig, bool with_means,
                       const RubberSheet* sheet = nullptr) {
  const Rig& ideal = ranger.rectifier().ideal_rig();
  if (raw.size() != ideal.size())
    throw ShapeError("stereo: " + std::to_string(raw.size()) + " images for a rig of " +
                     std::to_string(ideal.size()) + " cameras");
  const MatchSetup& setup = ranger.setup();
  MatchView view;
  view.cameras = ranger.cameras();
  const std::size_t n = view.cameras.size();
  for (int cam : view.cameras) {
    view.models.push_back(ideal.cameras[cam].model);
    view.T_world_camera.push_back(ideal.T_world_camera(T_world_rig, cam));
  }
  view.images.resize(n);
  if (with_means) view.means.resize(n);
  // Cameras side by side (each stage is parallel inside too, so three cameras fill two cores).
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t slot) {
    const int cam = view.cameras[slot];
    const Rectifier& rect = ranger.rectifier();
    if (sheet && slot > 0) {  // the reference camera is never corrected
      const RubberSheetField& field = sheet->fields()[slot];
      const auto map = rect.corrected_map(cam, [&](const Vec2& p) { return field.at(p); });
      view.images[slot] = rect.rectify(cam, raw[cam], setup.border_px(), setup.params.colour, map);
    } else {
      view.images[slot] = rect.rectify(cam, raw[cam], setup.border_px(), setup.params.colour);
    }
    quantise(view.images[slot]);
    if (with_means) view.means[slot] = window_means(view.images[slot], setup.window);
  });
  return view;
}

}  // namespace

void StereoParams::validate(const std::string& where) const {
  auto bad = [&](const char* key, const std::string& why) { throw InputError(where, 0, key, why); };
  if (max_features < 1 || max_features > 1000000) bad("max_features", "must be in 1..1000000");
  if (variance_radius_px < 1 || variance_radius_px > 10) bad("variance_radius_px", "must be 1..10");
  if (nms_radius_px < 0 || nms_radius_px > 20) bad("nms_radius_px", "must be in 0..20");
  if (!(min_variance >= 0) || !std::isfinite(min_variance)) bad("min_variance", "must be >= 0");
  if (spread_cell_px < 0 || spread_cell_px > 1000) bad("spread_cell_px", "must be in 0..1000");
  if (!(window_area_px >= 1 && window_area_px <= 1600)) bad("window_area_px", "must be 1..1600");
  if (!(mean_clip >= 0 && mean_clip <= 255)) bad("mean_clip", "must be in 0..255 grey levels");
  if (fine_radius_px < 0 || fine_radius_px > 8) bad("fine_radius_px", "must be in 0..8");
  if (!(fine_penalty >= 0) || !std::isfinite(fine_penalty)) bad("fine_penalty", "must be >= 0");
  if (!(step_px >= 0.1 && step_px <= 20)) bad("step_px", "must be in 0.1..20 px");
  if (!(voxel_m > 0 && voxel_m < 1)) bad("voxel_m", "must be in (0, 1) m");
  if (!(min_range_m > 0)) bad("min_range_m", "must be positive");
  if (!(max_range_m > min_range_m && max_range_m < 1000))
    bad("max_range_m", "must exceed min_range_m and be below 1000 m");
  if (std::set<int>(cameras.begin(), cameras.end()).size() != cameras.size())
    bad("cameras", "lists a camera twice");
}

StereoRanger::StereoRanger(const Rig& rig, const StereoParams& params)
    : rectifier_(rig), setup_(make_match_setup(params)) {
  sectors_ = assign_sectors(rectifier_.ideal_rig(), used_cameras(rig, params), setup_.margin_px(),
                            params.max_range_m);
}

MatchView StereoRanger::prepare(const std::vector<ImageU8>& raw, const Pose& T_world_rig) const {
  return prepare_view(*this, raw, T_world_rig, true);
}

ViewRanges StereoRanger::range_images(const std::vector<ImageU8>& raw, const Pose& T_world_rig,
                                      const std::string& view_id) const {
  ViewRanges out;
  out.view_id = view_id;
  out.features = match(prepare_view(*this, raw, T_world_rig, false));
  return out;
}

ViewRanges StereoRanger::range_images(const std::vector<ImageU8>& raw, const Pose& T_world_rig,
                                      const std::string& view_id, RubberSheet& sheet) const {
  if (sheet.cameras() != cameras())
    throw ShapeError("stereo: the rubber sheet was made for other cameras");
  const MatchView view = prepare_view(*this, raw, T_world_rig, false, &sheet);
  const auto points =
      pick_interest_points(view.images, sectors_, setup_.params, setup_.window.radius + 1);
  std::vector<FineMatch> fine;
  ViewRanges out;
  out.view_id = view_id;
  out.features = match_features(view, setup_, points, &fine);
  // Pixels back into the rig's rectification (scoring and self-calibration read the raw pixel
  // through the rig), with the field this view was ranged with.
  for (std::size_t i = 0; i < points.size(); ++i)
    out.features[i].pixel += sheet.offset(std::size_t(points[i].slot), out.features[i].pixel);
  sheet.add_view(fine);
  return out;
}

ViewRanges StereoRanger::range_view(const io::Dataset& dataset, std::size_t view_index,
                                    RubberSheet& sheet) const {
  const auto images = read_textured_images(dataset, view_index, cameras());
  const io::ViewRecord& v = dataset.views[view_index];
  return range_images(images, v.T_world_rig, v.id, sheet);
}

RubberSheet StereoRanger::make_rubber_sheet(const RubberSheetParams& params) const {
  return RubberSheet(rectifier_.ideal_rig(), cameras(), params);
}

std::vector<RangedFeature> StereoRanger::match(const MatchView& view) const {
  const auto points =
      pick_interest_points(view.images, sectors_, setup_.params, setup_.window.radius + 1);
  return match_features(view, setup_, points);
}

ViewRanges StereoRanger::range_view(const io::Dataset& dataset, std::size_t view_index) const {
  const auto images = read_textured_images(dataset, view_index, cameras());
  const io::ViewRecord& v = dataset.views[view_index];
  return range_images(images, v.T_world_rig, v.id);
}

std::vector<ImageU8> read_textured_images(const io::Dataset& dataset, std::size_t view_index,
                                          const std::vector<int>& cameras) {
  if (view_index >= dataset.views.size())
    throw InputError(dataset.path("dataset.json"), 0, "views",
                     "view " + std::to_string(view_index) + " does not exist (" +
                         std::to_string(dataset.views.size()) + " views)");
  const io::ViewRecord& v = dataset.views[view_index];
  std::vector<ImageU8> images(dataset.rig.size());
  for (int cam : cameras) {
    if (cam >= int(v.textured.size()) || v.textured[cam].empty())
      throw InputError(dataset.path("dataset.json"), 0, "textured",
                       "view " + v.id + " has no textured image for camera " + std::to_string(cam));
    const RigCamera& rc = dataset.rig.cameras[cam];
    images[cam] = io::read_camera_image(dataset.path(v.textured[cam]), v.id, rc.name,
                                        rc.model.width, rc.model.height);
    if (!dataset.colour_gamma.empty()) correct_colour(images[cam], dataset.colour_gamma.at(cam));
  }
  return images;
}

ViewRanges range_view(const io::Dataset& dataset, std::size_t view_index,
                      const StereoParams& params) {
  return StereoRanger(dataset.rig, params).range_view(dataset, view_index);
}

}  // namespace evg::mapper

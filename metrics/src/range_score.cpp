#include "evg/metrics/range_score.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "ranges_dataset.hpp"

namespace evg::metrics {
namespace {

// Errors kept per group until the percentiles are taken.
struct Group {
  RangeCounts counts;
  std::vector<double> err_m, err_px;
  void add(const RangeVerdict& v, bool ranged, double px_per_m) {
    ++counts.features;
    if (!ranged) {
      ++counts.unranged;
      return;
    }
    counts.correct += v.correct();
    err_m.push_back(std::abs(v.z_m - v.z_true_m));
    err_px.push_back(err_m.back() * px_per_m);
  }
};

std::vector<double> percentiles(std::vector<double> values, const std::vector<double>& ps) {
  std::vector<double> out;
  std::sort(values.begin(), values.end());
  for (double p : ps) {
    if (values.empty()) {
      out.push_back(0.0);
      continue;
    }
    const double rank = p / 100.0 * double(values.size() - 1);
    const std::size_t lo = std::size_t(rank);
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    out.push_back(values[lo] + (rank - double(lo)) * (values[hi] - values[lo]));
  }
  return out;
}

RangeCounts finish(Group& g, const RangeScoreParams& params) {
  g.counts.error_m_percentiles = percentiles(g.err_m, params.percentiles);
  g.counts.error_px_percentiles = percentiles(g.err_px, params.percentiles);
  return g.counts;
}

double farthest_baseline(const Rig& rig, int cam, const std::vector<int>& used) {
  double b = 0;
  for (int other : used)
    b = std::max(b, (rig.cameras.at(other).T_rig_camera.translation() -
                     rig.cameras.at(cam).T_rig_camera.translation())
                        .norm());
  return b;
}

// The truth images of one view, read on first use.
struct ViewTruth {
  std::vector<ImageF> depth;
  std::vector<ImageU8> material;
};

RangeVerdict judge(const evg::RangedFeature& f, const Rig& rig, const ViewTruth& truth,
                   double tolerance_m_per_z2) {
  RangeVerdict v;
  const CameraModel& m = rig.cameras.at(f.camera).model;
  // The rectified pixel sampled this raw pixel (the reported distortion), which the truth indexes.
  const Vec2 raw = m.raw_pixel_of_ideal(f.pixel);
  const int u = int(std::lround(raw.x())), w = int(std::lround(raw.y()));
  const ImageF& depth = truth.depth.at(f.camera);
  if (u < 0 || w < 0 || u >= depth.width || w >= depth.height) return v;
  v.z_true_m = depth.at(u, w);
  if (!(v.z_true_m > 0) || !std::isfinite(v.z_true_m)) return v;
  v.has_truth = true;
  v.material = truth.material.at(f.camera).at(u, w);
  const Vec3 d_camera =
      Vec3((f.pixel.x() - m.cx) / m.fx, (f.pixel.y() - m.cy) / m.fy, 1.0).normalized();
  v.z_m = f.best_range() * d_camera.z();
  v.tolerance_m = tolerance_m_per_z2 * v.z_true_m * v.z_true_m;
  if (!f.ranges.empty())
    v.outside_search = v.z_true_m < f.ranges.front() * d_camera.z() - v.tolerance_m ||
                       v.z_true_m > f.ranges.back() * d_camera.z() + v.tolerance_m;
  return v;
}

ViewTruth read_view_truth(const io::Dataset& ds, const io::TruthView& tv) {
  ViewTruth t;
  for (std::size_t c = 0; c < tv.depth.size(); ++c) {
    t.depth.push_back(tv.depth[c].empty() ? ImageF() : io::read_image_f32(ds.path(tv.depth[c])));
    t.material.push_back(tv.material[c].empty() ? ImageU8()
                                                : io::read_image_u8(ds.path(tv.material[c])));
  }
  return t;
}

}  // namespace

namespace detail {
io::Dataset dataset_of_ranges(const io::RangesFile& ranges, const std::string& dataset_dir) {
  io::Dataset ds = io::read_dataset(dataset_dir);
  if (ranges.rig) {
    if (ranges.rig->size() != ds.rig.size())
      throw InputError(dataset_dir + "/dataset.json", 0, "rig",
                       "the ranges were made with a rig of " + std::to_string(ranges.rig->size()) +
                           " cameras, the data set has " + std::to_string(ds.rig.size()));
    ds.rig = *ranges.rig;
  }
  return ds;
}
}  // namespace detail

void RangeScoreParams::validate() const {
  if (!(tolerance_px > 0 && tolerance_px < 100))
    throw InputError("range score", 0, "tolerance_px", "must be in (0, 100) px");
  for (double p : percentiles)
    if (!(p >= 0 && p <= 100))
      throw InputError("range score", 0, "percentiles", "must be within 0..100");
}

RangeScore score_ranges(const io::RangesFile& ranges, const std::string& dataset_dir,
                        const RangeScoreParams& params, const ProgressFn& progress) {
  params.validate();
  const io::Dataset ds = detail::dataset_of_ranges(ranges, dataset_dir);
  const io::DatasetTruth truth = io::read_truth(dataset_dir);
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < ds.views.size(); ++i) index[ds.views[i].id] = i;
  std::vector<int> used = ranges.cameras;
  if (used.empty())
    for (int c = 0; c < int(ds.rig.size()); ++c) used.push_back(c);
  RangeScore score;
  score.params = params;
  Group overall;
  std::map<std::string, Group> by_material, by_camera;
  for (std::size_t n = 0; n < ranges.views.size(); ++n) {
    const evg::ViewRanges& view = ranges.views[n];
    const auto it = index.find(view.view_id);
    if (it == index.end() || it->second >= truth.views.size())
      throw InputError(dataset_dir + "/dataset.json", 0, view.view_id,
                       "the ranges name a view the data set (or its truth) does not have");
    const ViewTruth vt = read_view_truth(ds, truth.views[it->second]);
    Group this_view;
    for (const evg::RangedFeature& f : view.features) {
      const CameraModel& m = ds.rig.cameras.at(f.camera).model;
      const double fb = m.fx * farthest_baseline(ds.rig, f.camera, used);
      const RangeVerdict v = judge(f, ds.rig, vt, params.tolerance_px / fb);
      if (!v.has_truth) {
        ++score.no_truth;
        continue;
      }
      if (v.outside_search) {
        ++score.outside_search;
        continue;
      }
      const double px_per_m = fb / (v.z_true_m * v.z_true_m);
      const std::string material =
          v.material < int(truth.material_names.size()) ? truth.material_names[v.material] : "none";
      for (Group* g : {&overall, &by_material[material],
                       &by_camera["cam" + std::to_string(f.camera)], &this_view})
        g->add(v, f.best >= 0, px_per_m);
    }
    score.by_view.emplace_back(view.view_id, this_view.counts.correct_fraction());
    if (progress) progress("score ranges", n + 1, ranges.views.size());
  }
  score.views = ranges.views.size();
  score.overall = finish(overall, params);
  for (auto& [name, g] : by_material) score.by_material[name] = finish(g, params);
  for (auto& [name, g] : by_camera) score.by_camera[name] = finish(g, params);
  return score;
}

}  // namespace evg::metrics

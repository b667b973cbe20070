#include "evg/metrics/likelihood_calibration.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <unordered_map>

#include "evg/core/error.hpp"
#include "evg/io/dataset.hpp"
#include "evg/io/image_io.hpp"
#include "ranges_dataset.hpp"

namespace evg::metrics {
namespace {

/// Sums per bin, plus the per-feature totals; added in a fixed order, so deterministic.
struct Tally {
  std::vector<double> predicted, hits, top_predicted, top_hits;
  std::vector<std::size_t> count, top_count;
  std::size_t features = 0, top_correct = 0, top_near = 0;
  double confidence = 0, log_loss = 0, true_probability = 0;

  explicit Tally(int bins = 0)
      : predicted(std::size_t(bins)),
        hits(std::size_t(bins)),
        top_predicted(std::size_t(bins)),
        top_hits(std::size_t(bins)),
        count(std::size_t(bins)),
        top_count(std::size_t(bins)) {}

  void add(const Tally& o) {
    for (std::size_t b = 0; b < count.size(); ++b) {
      predicted[b] += o.predicted[b];
      hits[b] += o.hits[b];
      top_predicted[b] += o.top_predicted[b];
      top_hits[b] += o.top_hits[b];
      count[b] += o.count[b];
      top_count[b] += o.top_count[b];
    }
    features += o.features;
    top_correct += o.top_correct;
    top_near += o.top_near;
    confidence += o.confidence;
    log_loss += o.log_loss;
    true_probability += o.true_probability;
  }
};

std::size_t bin_of(double p, std::size_t bins) {
  return std::min(bins - 1, std::size_t(std::max(0.0, p) * double(bins)));
}

void add_feature(Tally& t, const std::vector<double>& posterior, int truth) {
  const std::size_t bins = t.count.size();
  std::size_t top = 0;
  for (std::size_t k = 0; k < posterior.size(); ++k) {
    const double p = posterior[k];
    const std::size_t b = bin_of(p, bins);
    t.predicted[b] += p;
    t.hits[b] += int(k) == truth;
    ++t.count[b];
    if (p > posterior[top]) top = k;
  }
  const double p_top = posterior[top], p_true = posterior[std::size_t(truth)];
  const std::size_t b = bin_of(p_top, bins);
  t.top_predicted[b] += p_top;
  t.top_hits[b] += int(top) == truth;
  ++t.top_count[b];
  ++t.features;
  t.top_correct += int(top) == truth;
  t.top_near += std::abs(int(top) - truth) <= 1;
  t.confidence += p_top;
  t.log_loss -= std::log(std::max(p_true, kLogLossFloor));
  t.true_probability += p_true;
}

std::vector<ReliabilityBin> finish_bins(const std::vector<double>& predicted,
                                        const std::vector<double>& hits,
                                        const std::vector<std::size_t>& count, double* error) {
  std::vector<ReliabilityBin> out;
  std::size_t total = 0;
  for (std::size_t n : count) total += n;
  *error = 0;
  for (std::size_t b = 0; b < count.size(); ++b) {
    ReliabilityBin r;
    r.lower = double(b) / double(count.size());
    r.upper = double(b + 1) / double(count.size());
    r.count = count[b];
    if (r.count) {
      r.mean_predicted = predicted[b] / double(r.count);
      r.frequency = hits[b] / double(r.count);
      *error += double(r.count) / double(total) * std::abs(r.mean_predicted - r.frequency);
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace

int hypothesis_holding(const std::vector<float>& ranges, double t) {
  const std::size_t n = ranges.size();
  if (n == 0 || !std::isfinite(t)) return -1;
  if (n == 1) return t == double(ranges[0]) ? 0 : -1;
  // Interval k: from half-way to k - 1 to half-way to k + 1 (the ends mirrored outwards).
  auto lower = [&](std::size_t k) {
    return k == 0 ? 1.5 * double(ranges[0]) - 0.5 * double(ranges[1])
                  : 0.5 * (double(ranges[k - 1]) + double(ranges[k]));
  };
  const double last_upper = 1.5 * double(ranges[n - 1]) - 0.5 * double(ranges[n - 2]);
  if (t < lower(0) || t >= last_upper) return -1;
  std::size_t k = 0;
  while (k + 1 < n && t >= lower(k + 1)) ++k;
  return int(k);
}

TrueHypotheses true_hypotheses(const io::RangesFile& ranges, const std::string& dataset_dir,
                               const ProgressFn& progress) {
  const io::Dataset ds = detail::dataset_of_ranges(ranges, dataset_dir);
  const io::DatasetTruth truth = io::read_truth(dataset_dir);
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < ds.views.size(); ++i) index[ds.views[i].id] = i;
  // Every view named is checked before any truth image is read.
  std::vector<std::size_t> truth_view(ranges.views.size());
  for (std::size_t n = 0; n < ranges.views.size(); ++n) {
    const auto it = index.find(ranges.views[n].view_id);
    if (it == index.end() || it->second >= truth.views.size())
      throw InputError(dataset_dir + "/dataset.json", 0, ranges.views[n].view_id,
                       "the ranges name a view the data set (or its truth) does not have");
    truth_view[n] = it->second;
  }
  std::vector<TrueHypotheses> per_view(ranges.views.size());
  std::size_t done = 0;
  std::mutex progress_mutex;  // progress reports come one at a time
  tbb::parallel_for(std::size_t(0), ranges.views.size(), [&](std::size_t n) {
    const io::TruthView& tv = truth.views[truth_view[n]];
    std::vector<ImageF> depth;
    for (const std::string& path : tv.depth)
      depth.push_back(path.empty() ? ImageF() : io::read_image_f32(ds.path(path)));
    TrueHypotheses& out = per_view[n];
    const auto& features = ranges.views[n].features;
    for (std::size_t i = 0; i < features.size(); ++i) {
      const RangedFeature& f = features[i];
      if (f.best < 0) {
        ++out.unranged;
        continue;
      }
      const CameraModel& m = ds.rig.cameras.at(std::size_t(f.camera)).model;
      const ImageF& d = depth.at(std::size_t(f.camera));
      // The rectified pixel sampled this raw pixel (the reported distortion); the truth is raw.
      const Vec2 raw = m.raw_pixel_of_ideal(f.pixel);
      const long u = std::lround(raw.x()), w = std::lround(raw.y());
      const float z =
          (u < 0 || w < 0 || u >= d.width || w >= d.height) ? 0.0f : d.at(int(u), int(w));
      if (!(z > 0) || !std::isfinite(z)) {
        ++out.no_truth;
        continue;
      }
      const Vec3 ray((f.pixel.x() - m.cx) / m.fx, (f.pixel.y() - m.cy) / m.fy, 1.0);
      const int k = hypothesis_holding(f.ranges, double(z) * ray.norm());  // z -> along the ray
      if (k < 0) {
        ++out.outside_search;
        continue;
      }
      out.features.push_back({n, i, k});
    }
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress("truth of views", ++done, ranges.views.size());
    }
  });
  TrueHypotheses all;
  for (TrueHypotheses& v : per_view) {
    all.features.insert(all.features.end(), v.features.begin(), v.features.end());
    all.no_truth += v.no_truth;
    all.outside_search += v.outside_search;
    all.unranged += v.unranged;
  }
  return all;
}

LikelihoodCalibration measure_likelihood(const io::RangesFile& ranges, const TrueHypotheses& truths,
                                         const PosteriorFn& posterior, int bin_count) {
  if (bin_count < 2 || bin_count > 1000)
    throw InputError("likelihood", 0, "bins",
                     "must be in 2..1000, got " + std::to_string(bin_count));
  const auto& features = truths.features;
  // A fixed grain and a deterministic reduce: the same sums in the same order for any threads.
  const Tally tally = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, features.size(), 4096), Tally(bin_count),
      [&](const tbb::blocked_range<std::size_t>& r, Tally t) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const TrueHypothesis& h = features[i];
          const RangedFeature& f = ranges.views.at(h.view).features.at(h.feature);
          const std::vector<double> p = posterior(f);
          if (p.size() != f.costs.size() || std::size_t(h.index) >= p.size())
            throw ShapeError("likelihood: a posterior of " + std::to_string(p.size()) +
                             " values for a curve of " + std::to_string(f.costs.size()));
          add_feature(t, p, h.index);
        }
        return t;
      },
      [](Tally a, const Tally& b) {
        a.add(b);
        return a;
      });
  LikelihoodCalibration c;
  c.features = tally.features;
  c.bins = finish_bins(tally.predicted, tally.hits, tally.count, &c.calibration_error);
  c.top_bins =
      finish_bins(tally.top_predicted, tally.top_hits, tally.top_count, &c.top_calibration_error);
  if (c.features) {
    const double n = double(c.features);
    c.top_accuracy = double(tally.top_correct) / n;
    c.top_within_one = double(tally.top_near) / n;
    c.mean_confidence = tally.confidence / n;
    c.mean_log_loss = tally.log_loss / n;
    c.mean_true_probability = tally.true_probability / n;
  }
  return c;
}

}  // namespace evg::metrics

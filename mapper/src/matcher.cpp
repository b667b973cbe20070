// The fast matcher: contiguous RGBX windows, a per-feature cache of window costs shared by
// neighbouring hypotheses' fine searches, TBB over features.
#include "evg/mapper/matcher.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "evg/mapper/matcher_kernel.hpp"
#include "evg/mapper/matcher_tracks.hpp"

namespace evg::mapper {
namespace {

// Window costs already computed for one feature in one camera, keyed by pixel.
class CostCache {
 public:
  CostCache() : keys_(kSize), stamps_(kSize, 0), values_(kSize) {}
  void clear() { ++stamp_, used_ = 0; }
  // Pointer to the cached value of `key`, or nullptr; `slot` receives where to insert.
  const float* find(std::uint32_t key, std::size_t* slot) const {
    std::size_t i = (key * 2654435761u) >> (32 - kBits);
    while (stamps_[i] == stamp_) {
      if (keys_[i] == key) return &values_[i];
      i = (i + 1) & (kSize - 1);
    }
    *slot = i;
    return nullptr;
  }
  void insert(std::size_t slot, std::uint32_t key, float value) {
    if (used_ >= kSize * 3 / 4) return;  // full: callers just recompute
    keys_[slot] = key, stamps_[slot] = stamp_, values_[slot] = value, ++used_;
  }

 private:
  static constexpr int kBits = 12;
  static constexpr std::size_t kSize = std::size_t(1) << kBits;
  std::vector<std::uint32_t> keys_;
  std::vector<std::uint32_t> stamps_;
  std::vector<float> values_;
  std::uint32_t stamp_ = 1;
  std::size_t used_ = 0;
};

struct Scratch {
  std::vector<float> patch;
  std::vector<CostCache> caches;
};

std::vector<WindowSpan> spans_for(const MatchWindow& w, const MatchImage& img) {
  std::vector<WindowSpan> spans;
  for (const WindowRun& r : w.runs)
    spans.push_back(
        {std::ptrdiff_t(r.dy) * std::ptrdiff_t(img.stride()) + 4 * r.dx0, 4 * r.length});
  return spans;
}

// Everything constant over one view's features.
struct ViewKernel {
  const MatchView& view;
  const MatchSetup& setup;
  std::vector<std::vector<WindowSpan>> spans;  // per slot
  std::vector<Eigen::Vector2i> offsets;
  float clip;
  float area;
  float samples;  // window pixels times channels

  // Window cost at pixel t of slot j against `patch` with means mu_a [grey levels^2].
  float cost(const float* patch, const float* mu_a, int j, const Eigen::Vector2i& t) const {
    const float ssd =
        window_ssd(patch, view.images[j].at(t.x(), t.y()), spans[j].data(), int(spans[j].size()));
    const float* mu_b = view.means[j].at(t.x(), t.y());
    float correction = 0;
    for (int c = 0; c < view.images[j].channels; ++c) {
      const float d = mu_a[c] - mu_b[c];
      const float m = std::clamp(d, -clip, clip);
      correction += 2 * m * d - m * m;
    }
    return std::max(0.0f, ssd - area * correction) / samples;
  }
};

ViewKernel make_kernel(const MatchView& view, const MatchSetup& setup) {
  ViewKernel k{view,
               setup,
               {},
               fine_offsets(setup.params.fine_radius_px),
               float(setup.params.mean_clip),
               float(setup.window.area),
               float(setup.window.area * view.images.front().channels)};
  for (const MatchImage& img : view.images) k.spans.push_back(spans_for(setup.window, img));
  return k;
}

// Best cost over the fine search around the nominal pixel, with the offset penalty.
float fine_search(const ViewKernel& k, const float* patch, const float* mu_a, const Track& t,
                  double r, CostCache& cache) {
  const MatchImage& img = k.view.images[t.slot];
  const Vec2 nominal = t.pixel(r);
  Eigen::Vector2i q;
  if (!track_centre(nominal, img.width, img.height, k.setup.margin_px(), &q))
    return std::numeric_limits<float>::infinity();
  float best = std::numeric_limits<float>::infinity();
  for (const Eigen::Vector2i& o : k.offsets) {
    const Eigen::Vector2i p = q + o;
    const std::uint32_t key = std::uint32_t(p.y()) * 16384u + std::uint32_t(p.x());
    std::size_t slot = 0;
    const float* hit = cache.find(key, &slot);
    const float c = hit ? *hit : k.cost(patch, mu_a, t.slot, p);
    if (!hit) cache.insert(slot, key, c);
    const float penalty =
        float(k.setup.params.fine_penalty * (p.cast<double>() - nominal).squaredNorm());
    best = std::min(best, c + penalty);
  }
  return best;
}

RangedFeature match_one(const ViewKernel& k, const InterestPoint& ip, Scratch& scratch) {
  const MatchView& view = k.view;
  RangedFeature f;
  f.camera = view.cameras[ip.slot];
  f.pixel = Vec2(ip.x, ip.y);
  f.origin_world = view.T_world_camera[ip.slot].translation();
  f.direction_world = feature_direction(view, ip.slot, ip.x, ip.y);
  f.ranges = range_hypotheses(view, k.setup, ip.slot, f.direction_world);
  f.costs.assign(f.ranges.size(), 0.0f);
  // The feature's own window, spans back to back.
  scratch.patch.clear();
  const float* centre = view.images[ip.slot].at(ip.x, ip.y);
  for (const WindowSpan& s : k.spans[ip.slot])
    scratch.patch.insert(scratch.patch.end(), centre + s.offset, centre + s.offset + s.floats);
  const float* mu_a = view.means[ip.slot].at(ip.x, ip.y);
  const std::vector<Track> tracks = feature_tracks(view, ip.slot, f.direction_world);
  scratch.caches.resize(view.images.size());
  for (auto& c : scratch.caches) c.clear();
  float best = std::numeric_limits<float>::infinity();
  for (std::size_t h = 0; h < f.ranges.size(); ++h) {
    float total = 0;
    for (const Track& t : tracks)
      total += fine_search(k, scratch.patch.data(), mu_a, t, f.ranges[h], scratch.caches[t.slot]);
    f.costs[h] = total;
    if (total < best) best = total, f.best = int(h);
  }
  return f;
}

}  // namespace

std::vector<RangedFeature> match_features(const MatchView& view, const MatchSetup& setup,
                                          const std::vector<InterestPoint>& points) {
  std::vector<RangedFeature> features(points.size());
  if (points.empty()) return features;
  const ViewKernel kernel = make_kernel(view, setup);
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      Scratch& s = scratch.local();
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        features[i] = match_one(kernel, points[i], s);
                    });
  return features;
}

}  // namespace evg::mapper

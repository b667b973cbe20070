// The fast matcher: exact integer window SSDs over 16-bit fixed-point images (one dot product
// per window; sums of squares and means from a per-pixel table), a per-feature cache of window
// costs shared by neighbouring hypotheses' fine searches, TBB over features.
#include "evg/mapper/matcher.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <tuple>

#include "evg/mapper/matcher_kernel.hpp"
#include "evg/mapper/matcher_tracks.hpp"

namespace evg::mapper {
namespace {

// Window costs already computed for one feature in one camera: direct-mapped on the pixel's
// coordinates modulo 64. Hypotheses move monotonically along the track, so a pixel whose
// entry another evicts (64 px further on) is never asked for again; a miss only recomputes.
class CostCache {
 public:
  CostCache() : keys_(kSize, 0), values_(kSize) {}
  void next_feature() { stamp_ += std::uint64_t(1) << 32; }
  // The cached cost at (x, y), or nullptr; `slot` receives where to store it.
  const float* find(int x, int y, std::uint64_t* key, std::size_t* slot) const {
    *key = stamp_ | (std::uint64_t(std::uint32_t(y)) << 16) | std::uint32_t(x);
    *slot = (std::size_t(y & kMask) << kBits) | std::size_t(x & kMask);
    return keys_[*slot] == *key ? &values_[*slot] : nullptr;
  }
  void store(std::size_t slot, std::uint64_t key, float value) {
    keys_[slot] = key, values_[slot] = value;
  }

 private:
  static constexpr int kBits = 6;
  static constexpr int kMask = (1 << kBits) - 1;
  static constexpr std::size_t kSize = std::size_t(1) << (2 * kBits);
  std::vector<std::uint64_t> keys_;
  std::vector<float> values_;
  std::uint64_t stamp_ = 0;
};

struct Scratch {
  std::vector<std::int16_t> patch;
  std::vector<CostCache> caches;
};

// One camera's fixed-point image, window spans and per-pixel window stats.
struct SlotData {
  PackedImage image;
  std::vector<PackedSpan> spans;
  std::vector<WindowStats> stats;
  [[nodiscard]] const WindowStats& stats_at(int x, int y) const {
    return stats[std::size_t(y) * image.width + x];
  }
};

// The feature being matched: its patch and its window's stats.
struct FeatureWindow {
  const std::int16_t* patch;
  const WindowStats& stats;
};

// Everything constant over one view's features.
struct ViewKernel {
  const MatchView& view;
  const MatchSetup& setup;
  std::vector<SlotData> slots;
  std::vector<Eigen::Vector2i> offsets;
  float clip;
  float area;
  float samples;  // window pixels times channels
  float penalty;  // per px^2 of fine offset

  // Window cost at pixel t of slot j [grey levels^2].
  float cost(const FeatureWindow& a, int j, const Eigen::Vector2i& t) const {
    const SlotData& s = slots[j];
    const std::int64_t dot =
        window_dot(a.patch, s.image.at(t.x(), t.y()), s.spans.data(), int(s.spans.size()));
    const WindowStats& b = s.stats_at(t.x(), t.y());
    const std::int64_t ssd_fixed = a.stats.energy + b.energy - 2 * dot;
    const float ssd = float(double(ssd_fixed) * (1.0 / (kFixedPerGrey * kFixedPerGrey)));
    float correction = 0;
    for (int c = 0; c < s.image.channels; ++c) {
      const float d = a.stats.mean[c] - b.mean[c];
      const float m = std::clamp(d, -clip, clip);
      correction += 2 * m * d - m * m;
    }
    return std::max(0.0f, ssd - area * correction) / samples;
  }
};

ViewKernel make_kernel(const MatchView& view, const MatchSetup& setup) {
  ViewKernel k{view,
               setup,
               std::vector<SlotData>(view.images.size()),
               fine_offsets(setup.params.fine_radius_px),
               float(setup.params.mean_clip),
               float(setup.window.area),
               float(setup.window.area * view.images.front().channels),
               float(setup.params.fine_penalty)};
  tbb::parallel_for(std::size_t(0), view.images.size(), [&](std::size_t j) {
    SlotData& s = k.slots[j];
    s.image = pack_image(view.images[j]);
    s.spans = packed_spans(setup.window, s.image);
    s.stats = window_stats(s.image, setup.window);
  });
  return k;
}

// Best cost over the fine search around the nominal pixel, with the offset penalty.
float fine_search(const ViewKernel& k, const FeatureWindow& a, const Track& t, double r,
                  CostCache& cache) {
  const SlotData& s = k.slots[t.slot];
  const Vec2 nominal = t.pixel(r);
  Eigen::Vector2i q;
  if (!track_centre(nominal, s.image.width, s.image.height, k.setup.margin_px(), &q))
    return std::numeric_limits<float>::infinity();
  const float fx = float(q.x() - nominal.x()), fy = float(q.y() - nominal.y());
  float best = std::numeric_limits<float>::infinity();
  for (const Eigen::Vector2i& o : k.offsets) {
    const float ox = fx + float(o.x()), oy = fy + float(o.y());
    const float penalty = k.penalty * (ox * ox + oy * oy);
    if (penalty >= best) continue;  // costs are >= 0: this offset cannot win
    const Eigen::Vector2i p = q + o;
    std::uint64_t key = 0;
    std::size_t slot = 0;
    const float* hit = cache.find(p.x(), p.y(), &key, &slot);
    float c = 0;
    if (hit) {
      c = *hit;
    } else {
      c = k.cost(a, t.slot, p);
      cache.store(slot, key, c);
    }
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
  const SlotData& own = k.slots[ip.slot];
  gather_patch(own.image.at(ip.x, ip.y), own.spans, &scratch.patch);
  const FeatureWindow a{scratch.patch.data(), own.stats_at(ip.x, ip.y)};
  const std::vector<Track> tracks = feature_tracks(view, ip.slot, f.direction_world);
  scratch.caches.resize(view.images.size());
  for (auto& c : scratch.caches) c.next_feature();
  float best = std::numeric_limits<float>::infinity();
  for (std::size_t h = 0; h < f.ranges.size(); ++h) {
    float total = 0;
    for (const Track& t : tracks)
      total += fine_search(k, a, t, f.ranges[h], scratch.caches[t.slot]);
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
  // Work in raster order of each camera: neighbouring features have neighbouring tracks, so
  // their windows, energies and means are still in cache. Each writes its own slot.
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const InterestPoint &p = points[a], &q = points[b];
    return std::tie(p.slot, p.y, p.x) < std::tie(q.slot, q.y, q.x);
  });
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      Scratch& s = scratch.local();
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        features[order[i]] = match_one(kernel, points[order[i]], s);
                    });
  return features;
}

}  // namespace evg::mapper

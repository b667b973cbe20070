// The fast matcher: exact integer window SSDs over 16-bit fixed-point images (one dot product
// per window; sums of squares and means from per-pixel planes); per feature and camera every
// pixel of the fine-search strip (each row's span of the union of all hypotheses' discs, which
// overlap) costed once, a row at a time with vector code; TBB over features in raster order.
#include "evg/stereo/matcher.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <tuple>

#include "matcher_kernel.hpp"
#include "matcher_tracks.hpp"

namespace evg::mapper {
namespace {

// One feature's fine-search strip in one camera: the track's rounded centre per hypothesis
// and the window cost of every pixel some hypothesis' disc covers. Costs live in the strip's
// bounding box; per box row only the interval [row_lo, row_hi] the discs reach is costed.
struct Strip {
  std::vector<Eigen::Vector2i> centre;  // per hypothesis
  std::vector<Eigen::Vector2f> frac;    // centre - nominal, per hypothesis
  std::vector<char> visible;            // per hypothesis
  std::vector<float> cost;              // bounding box, row-major
  std::vector<int> row_lo, row_hi;      // per box row: pixels the discs reach
  int x0 = 0, y0 = 0, width = 0, height = 0;
  [[nodiscard]] float& at(int x, int y) {
    return cost[std::size_t(y - y0) * width + std::size_t(x - x0)];
  }
};

struct Scratch {
  std::vector<std::int16_t> patch;
  Strip strip;
  std::vector<std::vector<std::uint8_t>> choice;  // per track: chosen offset per hypothesis
};

// One camera's fixed-point image, window spans and per-pixel window stats.
struct SlotData {
  PackedImage image;
  std::vector<PackedSpan> spans;
  WindowStatsTable stats;
};

// Everything constant over one view's features.
struct ViewKernel {
  const MatchView& view;
  const MatchSetup& setup;
  std::vector<SlotData> slots;
  std::vector<Eigen::Vector2i> offsets;
  float clip;
  float area;
  float samples;               // window pixels times channels
  float penalty;               // per px^2 of fine offset
  std::vector<int> disc_half;  // fine-search disc: half width of the row at dy + radius
};

ViewKernel make_kernel(const MatchView& view, const MatchSetup& setup) {
  ViewKernel k{view,
               setup,
               std::vector<SlotData>(view.images.size()),
               fine_offsets(setup.params.fine_radius_px),
               float(setup.params.mean_clip),
               float(setup.window.area),
               float(setup.window.area * view.images.front().channels),
               float(setup.params.fine_penalty),
               {}};
  const int radius = setup.params.fine_radius_px;
  for (int dy = -radius; dy <= radius; ++dy) {
    int half = 0;
    while ((half + 1) * (half + 1) + dy * dy <= radius * radius) ++half;
    k.disc_half.push_back(half);
  }
  tbb::parallel_for(std::size_t(0), view.images.size(), [&](std::size_t j) {
    SlotData& s = k.slots[j];
    s.image = pack_image(view.images[j]);
    s.spans = packed_spans(setup.window, s.image);
    s.stats = window_stats(s.image, setup.window);
  });
  return k;
}

// The track's centre pixel per hypothesis, the bounding box of the discs around them and
// each box row's interval of disc pixels (marked kNotNeeded until cost_strip marks them).
void place_strip(const ViewKernel& k, const Track& t, const std::vector<float>& ranges,
                 Strip& strip) {
  const SlotData& s = k.slots[t.slot];
  const int n = int(ranges.size()), radius = k.setup.params.fine_radius_px;
  strip.centre.resize(n), strip.frac.resize(n), strip.visible.assign(n, 0);
  int lo_x = s.image.width, lo_y = s.image.height, hi_x = -1, hi_y = -1;
  for (int h = 0; h < n; ++h) {
    const Vec2 nominal = t.pixel(ranges[h]);
    Eigen::Vector2i& q = strip.centre[h];
    if (!track_centre(nominal, s.image.width, s.image.height, k.setup.margin_px(), &q)) continue;
    strip.visible[h] = 1;
    strip.frac[h] = Eigen::Vector2f(float(q.x() - nominal.x()), float(q.y() - nominal.y()));
    lo_x = std::min(lo_x, q.x()), hi_x = std::max(hi_x, q.x());
    lo_y = std::min(lo_y, q.y()), hi_y = std::max(hi_y, q.y());
  }
  strip.x0 = lo_x - radius, strip.y0 = lo_y - radius;
  strip.width = std::max(0, hi_x - lo_x + 2 * radius + 1);
  strip.height = std::max(0, hi_y - lo_y + 2 * radius + 1);
  strip.cost.resize(std::size_t(strip.width) * strip.height);  // row intervals: cost_strip
  strip.row_lo.assign(strip.height, std::numeric_limits<int>::max());
  strip.row_hi.assign(strip.height, std::numeric_limits<int>::min());
  for (int h = 0; h < n; ++h) {
    if (!strip.visible[h]) continue;
    const Eigen::Vector2i& q = strip.centre[h];
    for (int dy = -radius; dy <= radius; ++dy) {
      const int row = q.y() + dy - strip.y0, half = k.disc_half[dy + radius];
      strip.row_lo[row] = std::min(strip.row_lo[row], q.x() - half);
      strip.row_hi[row] = std::max(strip.row_hi[row], q.x() + half);
    }
  }
}

// Costs every pixel of each row's interval (the rare gaps between discs cost a little), row
// by row (memory order), fetching the window stats a few rows ahead: each row's first stats
// are otherwise a cache miss.
void cost_strip(const ViewKernel& k, const CostTerms& a, const std::int16_t* patch, int slot,
                Strip& strip) {
  constexpr int kAhead = 3;
  const SlotData& s = k.slots[slot];
  const auto prefetch_row = [&](int row) {
    if (row >= strip.height || strip.row_lo[row] > strip.row_hi[row]) return;
    const std::size_t lo = s.stats.index(strip.row_lo[row], strip.y0 + row);
    const std::size_t hi = s.stats.index(strip.row_hi[row], strip.y0 + row);
    for (std::size_t i = lo; i <= hi + 7; i += 8) __builtin_prefetch(&s.stats.energy_plane[i]);
    for (int c = 0; c < s.stats.channels; ++c)
      for (std::size_t i = lo; i <= hi + 15; i += 16) __builtin_prefetch(&s.stats.mean_plane[c][i]);
  };
  for (int row = 0; row < kAhead; ++row) prefetch_row(row);
  for (int row = 0; row < strip.height; ++row) {
    prefetch_row(row + kAhead);
    if (strip.row_lo[row] > strip.row_hi[row]) continue;  // no disc reaches this row
    const int y = strip.y0 + row, lo = strip.row_lo[row], count = strip.row_hi[row] - lo + 1;
    window_costs_row(patch, a, s.image, s.spans, s.stats, lo, y, count, &strip.at(lo, y));
  }
}

// Adds to each hypothesis' cost its best over the fine search, with the offset penalty (the
// offsets as strip index steps and floats once per strip; the same float arithmetic), and
// notes which offset won (the first of equals).
void add_fine_search(const ViewKernel& k, Strip& strip, std::vector<float>& costs,
                     std::vector<std::uint8_t>& choice) {
  constexpr int kMaxOffsets = 256;  // fine_radius_px <= 8: at most 197 offsets
  const int n = int(k.offsets.size());
  std::ptrdiff_t step[kMaxOffsets];
  float off_x[kMaxOffsets], off_y[kMaxOffsets];
  for (int i = 0; i < n; ++i) {
    step[i] = std::ptrdiff_t(k.offsets[i].y()) * strip.width + k.offsets[i].x();
    off_x[i] = float(k.offsets[i].x()), off_y[i] = float(k.offsets[i].y());
  }
  choice.assign(costs.size(), 0);
  for (std::size_t h = 0; h < costs.size(); ++h) {
    if (!strip.visible[h]) {
      costs[h] = std::numeric_limits<float>::infinity();
      continue;
    }
    const float* c = &strip.at(strip.centre[h].x(), strip.centre[h].y());
    const float fx = strip.frac[h].x(), fy = strip.frac[h].y();
    float best = std::numeric_limits<float>::infinity();
    int chosen = 0;
    for (int i = 0; i < n; ++i) {
      const float ox = fx + off_x[i], oy = fy + off_y[i];
      const float cost = c[step[i]] + k.penalty * (ox * ox + oy * oy);
      if (cost < best) best = cost, chosen = i;
    }
    costs[h] += best;
    choice[h] = std::uint8_t(chosen);
  }
}

// The fine search's choice at the best hypothesis, per track, refined to sub-pixel by the
// parabolas through the plain window costs (no offset penalty) of the chosen pixel's four
// neighbours: with parallel cameras a track's nominal row can be the same integer for every
// feature, and integer choices alone would then never see a shift below half a pixel.
void note_fine_matches(const ViewKernel& k, const InterestPoint& ip, const RangedFeature& f,
                       const std::vector<Track>& tracks, const Scratch& scratch, const CostTerms& a,
                       FineMatch* out) {
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    FineMatch& m = out[t];
    if (f.best < 0) continue;
    const Track& track = tracks[t];
    m.from_slot = ip.slot, m.to_slot = track.slot;
    m.from_pixel = Vec2(ip.x, ip.y);
    m.nominal = track.pixel(f.ranges[f.best]);
    const Eigen::Vector2i q(round_to_int(m.nominal.x()), round_to_int(m.nominal.y()));
    const Eigen::Vector2i chosen = q + k.offsets[scratch.choice[t][f.best]];
    Vec2 sub(0, 0);
    const SlotData& s = k.slots[track.slot];
    const int edge = k.setup.window.radius + 1;
    if (chosen.x() >= edge && chosen.y() >= edge && chosen.x() < s.image.width - edge &&
        chosen.y() < s.image.height - edge) {
      float row[3], up, down;
      window_costs_row(scratch.patch.data(), a, s.image, s.spans, s.stats, chosen.x() - 1,
                       chosen.y(), 3, row);
      window_costs_row(scratch.patch.data(), a, s.image, s.spans, s.stats, chosen.x(),
                       chosen.y() - 1, 1, &up);
      window_costs_row(scratch.patch.data(), a, s.image, s.spans, s.stats, chosen.x(),
                       chosen.y() + 1, 1, &down);
      sub = Vec2(parabola_vertex(row[0], row[1], row[2]), parabola_vertex(up, row[1], down));
    }
    m.displacement = chosen.cast<double>() + sub - m.nominal;
    const Vec2 along(track.v.x() * track.e.z() - track.e.x() * track.v.z(),
                     track.v.y() * track.e.z() - track.e.y() * track.v.z());
    m.track_direction = along.norm() > 0 ? Vec2(along.normalized()) : Vec2(1, 0);
  }
}

RangedFeature match_one(const ViewKernel& k, const InterestPoint& ip, Scratch& scratch,
                        FineMatch* fine) {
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
  CostTerms a;
  a.energy = own.stats.energy(ip.x, ip.y);
  for (int c = 0; c < 3; ++c) a.mean[c] = own.stats.mean(c, ip.x, ip.y);
  a.channels = own.image.channels, a.clip = k.clip, a.area = k.area, a.samples = k.samples;
  const std::vector<Track> tracks = feature_tracks(view, ip.slot, f.direction_world);
  scratch.choice.resize(tracks.size());
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    place_strip(k, tracks[t], f.ranges, scratch.strip);
    cost_strip(k, a, scratch.patch.data(), tracks[t].slot, scratch.strip);
    add_fine_search(k, scratch.strip, f.costs, scratch.choice[t]);
  }
  const auto best = std::min_element(f.costs.begin(), f.costs.end());  // the first minimum
  if (best != f.costs.end() && std::isfinite(*best)) f.best = int(best - f.costs.begin());
  if (fine) note_fine_matches(k, ip, f, tracks, scratch, a, fine);
  return f;
}

}  // namespace

std::vector<RangedFeature> match_features(const MatchView& view, const MatchSetup& setup,
                                          const std::vector<InterestPoint>& points,
                                          std::vector<FineMatch>* fine) {
  std::vector<RangedFeature> features(points.size());
  const std::size_t others = view.images.size() - 1;
  if (fine) fine->assign(points.size() * others, FineMatch{});
  if (points.empty()) return features;
  const ViewKernel kernel = make_kernel(view, setup);
  // Work camera by camera in 32 x 32 tiles, raster order inside each: neighbouring features
  // have neighbouring tracks, so their image rows and window stats are still in cache. Each
  // feature writes its own slot (deterministic).
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const InterestPoint &p = points[a], &q = points[b];
    constexpr int kTile = 32;
    return std::make_tuple(p.slot, p.y / kTile, p.x / kTile, p.y, p.x) <
           std::make_tuple(q.slot, q.y / kTile, q.x / kTile, q.y, q.x);
  });
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      Scratch& s = scratch.local();
                      for (std::size_t i = range.begin(); i != range.end(); ++i) {
                        const std::size_t p = order[i];
                        features[p] = match_one(kernel, points[p], s,
                                                fine ? fine->data() + p * others : nullptr);
                      }
                    });
  return features;
}

}  // namespace evg::mapper

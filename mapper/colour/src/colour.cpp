// Colour statistics, exposed cells, the paint driver and the colour-variance score.
#include "evg/colour/colour.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "colour_detail.hpp"
#include "evg/core/error.hpp"

namespace evg::mapper {
namespace {

constexpr double kGrey2PerUnit2 = 255.0 * 255.0;
constexpr std::size_t kImagesPerChunk = 8;  // bounds the observations held before the merge

struct Observation {
  std::int32_t slot;
  std::array<float, 3> rgb;
};

/// Per-image mean colour of each cell that won sampled pixels, in first-touch order.
std::vector<Observation> observations_of(const ImageU8& image, const detail::PixelSamples& samples,
                                         const std::vector<std::int32_t>& winners,
                                         std::vector<std::int32_t>& slot_to_obs) {
  std::vector<Observation> obs;
  std::vector<std::uint32_t> pixels;
  const int ch = image.channels;
  for (std::size_t n = 0; n < winners.size(); ++n) {
    const std::int32_t slot = winners[n];
    if (slot < 0) continue;
    std::int32_t& o = slot_to_obs[slot];
    if (o < 0) {
      o = std::int32_t(obs.size());
      obs.push_back({slot, {0, 0, 0}});
      pixels.push_back(0);
    }
    const std::uint8_t* px = &image.at(samples.u(n), samples.v(n));
    for (int c = 0; c < 3; ++c) obs[o].rgb[c] += px[ch == 3 ? c : 0];
    ++pixels[o];
  }
  for (std::size_t i = 0; i < obs.size(); ++i) {
    for (float& v : obs[i].rgb) v /= 255.0f * float(pixels[i]);
    slot_to_obs[obs[i].slot] = -1;  // leave the scratch clean for the next image
  }
  return obs;
}

bool skipped(const ColourSource& s, const ColourOptions& o) {
  return (!o.include_overhead && s.kind == io::ViewKind::kOverhead) ||
         (!o.include_training && s.kind == io::ViewKind::kTraining);
}

bool opaque_at(const DenseGrid<float>& g, int i, int j, int k, float thr) {
  const CellIndex c(i, j, k);
  return g.spec().contains(c) && g.at(c) > thr;
}

}  // namespace

void ColourOptions::validate() const {
  if (!std::isfinite(opaque_above))
    throw InputError("", 0, "opaque_above", "must be a finite log-odds value");
  if (pixel_stride < 1) throw InputError("", 0, "pixel_stride", "must be at least 1");
  if (!(near_m >= 0)) throw InputError("", 0, "near_m", "must be >= 0");
  if (!(max_range_m > near_m)) throw InputError("", 0, "max_range_m", "must exceed near_m");
}

void CellColourStats::add(const std::array<float, 3>& rgb) {
  ++count;
  for (int c = 0; c < 3; ++c) {
    const float delta = rgb[c] - mean[c];
    mean[c] += delta / float(count);
    m2[c] += delta * (rgb[c] - mean[c]);
  }
}

double CellColourStats::variance_grey2() const {
  if (count < 2) return 0.0;
  const double sum = double(m2[0]) + m2[1] + m2[2];
  return kGrey2PerUnit2 * sum / (3.0 * (count - 1));
}

std::ptrdiff_t CellColours::find(std::uint32_t linear) const {
  const auto it = std::lower_bound(cells.begin(), cells.end(), linear);
  return (it != cells.end() && *it == linear) ? it - cells.begin() : -1;
}

std::vector<std::uint32_t> exposed_opaque_cells(const DenseGrid<float>& g, float thr,
                                                std::size_t* opaque_count) {
  const CellIndex d = g.spec().dims;
  std::vector<std::vector<std::uint32_t>> per_slice(d.z());
  std::vector<std::size_t> opaque_per_slice(d.z(), 0);
  tbb::parallel_for(0, d.z(), [&](int k) {
    for (int j = 0; j < d.y(); ++j) {
      for (int i = 0; i < d.x(); ++i) {
        if (!(g.at(CellIndex(i, j, k)) > thr)) continue;
        ++opaque_per_slice[k];
        const bool enclosed = opaque_at(g, i - 1, j, k, thr) && opaque_at(g, i + 1, j, k, thr) &&
                              opaque_at(g, i, j - 1, k, thr) && opaque_at(g, i, j + 1, k, thr) &&
                              opaque_at(g, i, j, k - 1, thr) && opaque_at(g, i, j, k + 1, thr);
        if (!enclosed) per_slice[k].push_back(std::uint32_t(g.spec().linear(CellIndex(i, j, k))));
      }
    }
  });
  std::vector<std::uint32_t> cells;
  std::size_t opaque = 0;
  for (int k = 0; k < d.z(); ++k) {
    cells.insert(cells.end(), per_slice[k].begin(), per_slice[k].end());
    opaque += opaque_per_slice[k];
  }
  if (opaque_count) *opaque_count = opaque;
  return cells;
}

namespace detail {

void check_sources(const std::vector<ColourSource>& sources) {
  for (const ColourSource& s : sources) {
    if (s.image.width != s.camera.width || s.image.height != s.camera.height)
      throw ShapeError("view " + s.view_id + ": image is " + std::to_string(s.image.width) + "x" +
                       std::to_string(s.image.height) + ", its camera " +
                       std::to_string(s.camera.width) + "x" + std::to_string(s.camera.height));
    if (s.image.channels != 1 && s.image.channels != 3)
      throw ShapeError("view " + s.view_id + ": image has " + std::to_string(s.image.channels) +
                       " channels, expected 1 or 3");
  }
}

void paint_all(const std::vector<ColourSource>& sources, const ColourOptions& options,
               const WinnerFn& winner_fn, CellColours& colours, const ProgressFn& progress) {
  colours.stats.assign(colours.cells.size(), CellColourStats{});
  struct Scratch {
    std::vector<std::int32_t> slot_to_obs, winners;
  };
  tbb::enumerable_thread_specific<Scratch> scratch([&] {
    return Scratch{std::vector<std::int32_t>(colours.cells.size(), -1), {}};
  });
  for (std::size_t first = 0; first < sources.size(); first += kImagesPerChunk) {
    const std::size_t n = std::min(kImagesPerChunk, sources.size() - first);
    std::vector<std::vector<Observation>> chunk(n);
    std::vector<std::size_t> hits(n, 0), rays(n, 0);
    tbb::parallel_for(
        std::size_t(0), n,
        [&](std::size_t c) {
          const ColourSource& src = sources[first + c];
          if (skipped(src, options)) return;
          const PixelSamples samples(src.camera, options.pixel_stride);
          Scratch& s = scratch.local();
          s.winners.assign(samples.size(), -1);
          winner_fn(first + c, s.winners);
          rays[c] = samples.size();
          hits[c] = std::size_t(std::count_if(s.winners.begin(), s.winners.end(),
                                              [](std::int32_t w) { return w >= 0; }));
          chunk[c] = observations_of(src.image, samples, s.winners, s.slot_to_obs);
        },
        tbb::simple_partitioner());  // one image per task: images differ widely in cost
    for (std::size_t c = 0; c < n; ++c) {
      colours.rays += rays[c];
      colours.rays_hit += hits[c];
      for (const Observation& o : chunk[c]) colours.stats[o.slot].add(o.rgb);
    }
    if (progress) progress("colour", first + n, sources.size());
  }
}

CellSlots::CellSlots(const GridSpec& spec, const std::vector<std::uint32_t>& cells)
    : cells_(cells), row_length_(std::uint32_t(spec.dims.x())) {
  const std::size_t rows = std::size_t(spec.dims.y()) * std::size_t(spec.dims.z());
  row_begin_.assign(rows + 1, std::uint32_t(cells.size()));
  for (std::size_t n = cells.size(); n-- > 0;)
    row_begin_[cells[n] / row_length_] = std::uint32_t(n);
  for (std::size_t r = rows; r-- > 0;) row_begin_[r] = std::min(row_begin_[r], row_begin_[r + 1]);
}

std::int32_t CellSlots::operator()(std::uint32_t linear) const {
  const std::uint32_t row = linear / row_length_;
  const auto b = cells_.begin() + row_begin_[row], e = cells_.begin() + row_begin_[row + 1];
  const auto it = std::lower_bound(b, e, linear);
  return (it != e && *it == linear) ? std::int32_t(it - cells_.begin()) : -1;
}

}  // namespace detail

ColourScore score_colours(const CellColours& colours) {
  ColourScore s;
  double sum = 0.0;
  for (const CellColourStats& st : colours.stats) {
    if (st.count >= 1) ++s.cells_painted;
    if (st.count < 2) continue;
    ++s.cells_scored;
    sum += st.variance_grey2();
  }
  s.mean_variance = s.cells_scored ? sum / double(s.cells_scored) : 0.0;
  s.hit_fraction = colours.rays ? double(colours.rays_hit) / double(colours.rays) : 0.0;
  return s;
}

io::SparseColours to_sparse_colours(const CellColours& colours) {
  io::SparseColours out;
  out.spec = colours.spec;
  for (std::size_t i = 0; i < colours.cells.size(); ++i) {
    const CellColourStats& st = colours.stats[i];
    if (st.count == 0) continue;
    std::array<std::uint8_t, 3> rgb{};
    for (int c = 0; c < 3; ++c)
      rgb[c] = std::uint8_t(std::lround(std::clamp(st.mean[c], 0.0f, 1.0f) * 255.0f));
    out.cells.push_back(colours.cells[i]);
    out.rgb.push_back(rgb);
    out.variance.push_back(float(st.variance_grey2()));
  }
  return out;
}

}  // namespace evg::mapper

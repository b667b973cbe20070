#include "evg/metrics/grid_score.hpp"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <cctype>
#include <cmath>
#include <set>

#include "distance_histogram.hpp"
#include "evg/core/error.hpp"
#include "evg/metrics/distance_transform.hpp"
#include "spec_text.hpp"

namespace evg::metrics {
namespace {

using detail::describe;

constexpr auto kOccupiedClass = std::uint8_t(CellClass::kOccupied);
constexpr auto kEmptyClass = std::uint8_t(CellClass::kEmpty);
constexpr float kWithinOneCellSq = 3.0f;  // integer offsets with |d|^2 <= 3 are the 26 neighbours

struct BandAccumulator {
  CellCounts counts;
  detail::SquaredDistanceHistogram distances;
};
using Accumulators = std::vector<BandAccumulator>;

/// For each z layer, the indices into the band list (0 = "all") whose range holds its centre.
std::vector<std::vector<int>> bands_of_layers(const GridSpec& spec, double floor_z,
                                              const std::vector<HeightBand>& bands) {
  std::vector<std::vector<int>> of(spec.dims.z());
  for (int k = 0; k < spec.dims.z(); ++k) {
    const double h = spec.origin.z() + (k + 0.5) * spec.cell_size - floor_z;
    of[k].push_back(0);
    for (std::size_t b = 0; b < bands.size(); ++b)
      if (h >= bands[b].min_height_m && h < bands[b].max_height_m) of[k].push_back(int(b) + 1);
  }
  return of;
}

/// Runs visit(k, cell offset range, accumulators of this layer's bands) over all z layers in
/// parallel and merges the per-thread accumulators (integer sums: order does not matter).
template <class Visit>
Accumulators accumulate(const GridSpec& spec, const std::vector<std::vector<int>>& layer_bands,
                        std::size_t band_count, Visit visit) {
  tbb::combinable<Accumulators> per_thread([&] { return Accumulators(band_count); });
  const std::size_t layer = std::size_t(spec.dims.x()) * spec.dims.y();
  tbb::parallel_for(tbb::blocked_range<int>(0, spec.dims.z()),
                    [&](const tbb::blocked_range<int>& r) {
                      Accumulators& acc = per_thread.local();
                      for (int k = r.begin(); k != r.end(); ++k) {
                        BandAccumulator layer_acc;
                        visit(std::size_t(k) * layer, std::size_t(k + 1) * layer, layer_acc);
                        const std::vector<int>& ids = layer_bands[k];
                        for (std::size_t i = 0; i < ids.size(); ++i) {
                          acc[ids[i]].counts += layer_acc.counts;
                          if (i + 1 == ids.size()) {
                            acc[ids[i]].distances.merge(std::move(layer_acc.distances));
                          } else {
                            detail::SquaredDistanceHistogram copy = layer_acc.distances;
                            acc[ids[i]].distances.merge(std::move(copy));
                          }
                        }
                      }
                    });
  Accumulators total(band_count);
  per_thread.combine_each([&](Accumulators& a) {
    for (std::size_t b = 0; b < band_count; ++b) {
      total[b].counts += a[b].counts;
      total[b].distances.merge(std::move(a[b].distances));
    }
  });
  return total;
}

}  // namespace

std::vector<HeightBand> default_bands() {
  return {{"mouse", 0.0, 0.15}, {"knee", 0.15, 0.8}, {"eye", 0.8, 2.0}};
}

void ScoreParams::validate() const {
  thresholds.validate();
  std::set<std::string> names{"all"};
  for (const HeightBand& b : bands) {
    if (b.name.empty()) throw InputError("bands", 0, "name", "a band needs a name");
    for (char ch : b.name)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-')
        throw InputError("bands", 0, b.name, "band names use letters, digits, '_' and '-'");
    if (!names.insert(b.name).second)
      throw InputError("bands", 0, b.name, "band name used twice (\"all\" is reserved)");
    if (!(b.min_height_m < b.max_height_m) || !std::isfinite(b.min_height_m) ||
        !std::isfinite(b.max_height_m))
      throw InputError("bands", 0, b.name, "needs finite heights with min < max");
  }
}

DenseGrid<std::uint8_t> classify(const DenseGrid<float>& evidence, const Thresholds& t) {
  DenseGrid<std::uint8_t> classes(evidence.spec());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, evidence.size(), 1 << 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t n = r.begin(); n != r.end(); ++n)
                        classes[n] = std::uint8_t(t.classify(evidence[n]));
                    });
  return classes;
}

namespace {

/// Pass 1: the counts, and each predicted occupied observed cell's distance to the truth.
Accumulators measure_predicted(const DenseGrid<std::uint8_t>& classes,
                               const DenseGrid<std::uint8_t>& truth,
                               const std::vector<std::vector<int>>& layer_bands,
                               std::size_t band_count) {
  const DenseGrid<float> to_truth =
      squared_distance_transform(truth, FeatureTest{kTruthOccupied, kTruthOccupied});
  const std::uint8_t* c = classes.data();
  const std::uint8_t* t = truth.data();
  const float* d = to_truth.data();
  return accumulate(classes.spec(), layer_bands, band_count,
                    [&](std::size_t begin, std::size_t end, BandAccumulator& a) {
                      CellCounts& n = a.counts;
                      for (std::size_t i = begin; i < end; ++i) {
                        if (!(t[i] & kTruthObserved)) continue;
                        const bool occupied = t[i] & kTruthOccupied;
                        if (c[i] == kOccupiedClass) {
                          ++(occupied ? n.occupied_called_occupied : n.free_called_occupied);
                          n.predicted_near_true += d[i] <= kWithinOneCellSq;
                          a.distances.add(d[i]);
                        } else if (c[i] == kEmptyClass) {
                          ++(occupied ? n.occupied_called_empty : n.free_called_empty);
                        } else {
                          ++(occupied ? n.occupied_called_unknown : n.free_called_unknown);
                        }
                      }
                    });
}

/// Pass 2: each truly occupied observed cell's distance to the prediction.
Accumulators measure_true(const DenseGrid<std::uint8_t>& classes,
                          const DenseGrid<std::uint8_t>& truth,
                          const std::vector<std::vector<int>>& layer_bands,
                          std::size_t band_count) {
  const DenseGrid<float> to_predicted =
      squared_distance_transform(classes, FeatureTest{0xFF, kOccupiedClass});
  const std::uint8_t* t = truth.data();
  const float* d = to_predicted.data();
  constexpr std::uint8_t kSeenOccupied = kTruthObserved | kTruthOccupied;
  return accumulate(classes.spec(), layer_bands, band_count,
                    [&](std::size_t begin, std::size_t end, BandAccumulator& a) {
                      for (std::size_t i = begin; i < end; ++i) {
                        if ((t[i] & kSeenOccupied) != kSeenOccupied) continue;
                        a.counts.true_near_predicted += d[i] <= kWithinOneCellSq;
                        a.distances.add(d[i]);
                      }
                    });
}

}  // namespace

GridScore score_classes(const DenseGrid<std::uint8_t>& classes,
                        const DenseGrid<std::uint8_t>& truth, double floor_z,
                        const ScoreParams& params, const ProgressFn& progress) {
  params.validate();
  if (classes.spec() != truth.spec())
    throw ShapeError("the grid (" + describe(classes.spec()) + ") and the truth (" +
                     describe(truth.spec()) + ") differ in shape");
  const GridSpec& spec = classes.spec();
  const auto report = [&](std::size_t done) {
    if (progress) progress("score", done, 3);
  };
  const auto layer_bands = bands_of_layers(spec, floor_z, params.bands);
  const std::size_t band_count = params.bands.size() + 1;
  // One float distance grid alive at a time: each pass frees its own.
  Accumulators from_predicted = measure_predicted(classes, truth, layer_bands, band_count);
  report(1);
  Accumulators from_true = measure_true(classes, truth, layer_bands, band_count);
  report(2);

  GridScore score;
  score.spec = spec;
  score.floor_z = floor_z;
  score.thresholds = params.thresholds;
  score.cells = spec.cell_count();
  for (std::size_t i = 0; i < truth.size(); ++i)
    score.truly_occupied += (truth[i] & kTruthOccupied) != 0;
  for (std::size_t b = 0; b < band_count; ++b) {
    BandScore s;
    s.name = b == 0 ? "all" : params.bands[b - 1].name;
    if (b > 0) s.band = params.bands[b - 1];
    s.counts = from_predicted[b].counts;
    s.counts += from_true[b].counts;
    s.accuracy = from_predicted[b].distances.stats(spec.cell_size);
    s.completeness = from_true[b].distances.stats(spec.cell_size);
    score.bands.push_back(std::move(s));
  }
  report(3);
  return score;
}

}  // namespace evg::metrics

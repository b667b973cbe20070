// Which cells of the partial map are scored: occupied cells, surfaces seen from free space
// first, dealt round-robin over blocks so they spread over the volume.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>

#include "evg/core/error.hpp"
#include "evg/register/register.hpp"

namespace evg::mapper {
namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser: a fixed pseudo-random order
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

struct Candidate {
  std::uint32_t cell;      // linear index
  std::uint32_t tier;      // 0: a 6-neighbour is empty; 1: other occupied cells
  std::uint64_t block;     // linear index of its block
  std::uint32_t rank = 0;  // place within its block and tier
};

bool has_empty_neighbour(const DenseGrid<float>& g, const CellIndex& c, float empty) {
  const GridSpec& s = g.spec();
  for (int a = 0; a < 3; ++a)
    for (int d = -1; d <= 1; d += 2) {
      CellIndex n = c;
      n[a] += d;
      if (s.contains(n) && g.at(n) < empty) return true;
    }
  return false;
}

std::vector<Candidate> candidates(const DenseGrid<float>& g, const RegisterParams& p) {
  const GridSpec& s = g.spec();
  const int b = p.spread_cells;
  const CellIndex blocks = (s.dims.array() + b - 1) / b;
  std::vector<std::vector<Candidate>> per_slice(std::size_t(s.dims.z()));
  tbb::parallel_for(0, s.dims.z(), [&](int k) {
    auto& out = per_slice[std::size_t(k)];
    for (int j = 0; j < s.dims.y(); ++j)
      for (int i = 0; i < s.dims.x(); ++i) {
        const CellIndex c(i, j, k);
        if (!(g.at(c) > p.occupied_log_odds)) continue;
        const std::uint64_t block =
            std::uint64_t(i / b) + std::uint64_t(blocks.x()) *
                                       (std::uint64_t(j / b) + std::uint64_t(blocks.y()) * (k / b));
        out.push_back({std::uint32_t(s.linear(c)),
                       has_empty_neighbour(g, c, p.empty_log_odds) ? 0u : 1u, block});
      }
  });
  std::vector<Candidate> all;
  for (auto& v : per_slice) all.insert(all.end(), v.begin(), v.end());
  return all;
}

}  // namespace

std::vector<Vec3> select_samples(const DenseGrid<float>& partial, const RegisterParams& params) {
  params.validate();
  std::vector<Candidate> c = candidates(partial, params);
  if (c.size() > params.samples) {
    // Within a block and tier, a pseudo-random order gives each cell its rank.
    std::sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) {
      if (a.tier != b.tier) return a.tier < b.tier;
      if (a.block != b.block) return a.block < b.block;
      if (mix(a.cell) != mix(b.cell)) return mix(a.cell) < mix(b.cell);
      return a.cell < b.cell;
    });
    for (std::size_t i = 1; i < c.size(); ++i)
      if (c[i].tier == c[i - 1].tier && c[i].block == c[i - 1].block) c[i].rank = c[i - 1].rank + 1;
    // Deal: tier first, then one cell per block per round, blocks in a fixed shuffled order.
    std::nth_element(c.begin(), c.begin() + std::ptrdiff_t(params.samples), c.end(),
                     [](const Candidate& a, const Candidate& b) {
                       if (a.tier != b.tier) return a.tier < b.tier;
                       if (a.rank != b.rank) return a.rank < b.rank;
                       if (a.block != b.block) return mix(a.block) < mix(b.block);
                       return a.cell < b.cell;
                     });
    c.resize(params.samples);
    std::sort(c.begin(), c.end(),
              [](const Candidate& a, const Candidate& b) { return a.cell < b.cell; });
  }
  std::vector<Vec3> out;
  out.reserve(c.size());
  const GridSpec& s = partial.spec();
  for (const Candidate& k : c) out.push_back(s.centre(s.cell_of_linear(k.cell)));
  return out;
}

namespace {

// What each sample aims at on every level: `own` read at it, or 1 (Residual).
void set_targets(PartialSamples& out, const DenseGrid<float>& partial,
                 const RegisterParams& params) {
  const std::size_t n = out.points.size();
  if (params.residual != Residual::kMatchPartial) {  // 1 for one-minus; planes read none
    out.target.assign(std::size_t(params.levels), std::vector<float>(n, 1.0f));
    return;
  }
  const RegistrationTarget own(partial, params);
  out.target.resize(std::size_t(params.levels));
  for (int l = 0; l < params.levels; ++l) {
    std::vector<float>& aim = out.target[std::size_t(l)];
    aim.resize(n);
    tbb::parallel_for(std::size_t(0), n,
                      [&](std::size_t i) { aim[i] = float(own.probability(l, out.points[i])); });
  }
}

}  // namespace

PartialSamples prepare_samples(const DenseGrid<float>& partial, const RegisterParams& params) {
  PartialSamples out;
  out.points = select_samples(partial, params);
  set_targets(out, partial, params);
  return out;
}

PartialSamples prepare_point_samples(const std::vector<Vec3>& points, const GridSpec& spec,
                                     const RegisterParams& params, const DenseGrid<float>* own) {
  params.validate();
  if (params.residual == Residual::kMatchPartial && !own)
    throw InputError("register", 0, "residual", "match needs the partial's own map of its points");
  struct Point {
    std::uint32_t index;
    std::uint64_t block;
    std::uint32_t rank = 0;
  };
  const int b = params.spread_cells;
  const CellIndex blocks = (spec.dims.array() + b - 1) / b;
  std::vector<Point> c;
  c.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const CellIndex cell = spec.cell_of(points[i]);
    if (!spec.contains(cell)) continue;
    const std::uint64_t block =
        std::uint64_t(cell.x() / b) +
        std::uint64_t(blocks.x()) *
            (std::uint64_t(cell.y() / b) + std::uint64_t(blocks.y()) * (cell.z() / b));
    c.push_back({std::uint32_t(i), block});
  }
  if (c.size() > params.samples) {
    std::sort(c.begin(), c.end(), [](const Point& x, const Point& y) {
      if (x.block != y.block) return x.block < y.block;
      if (mix(x.index) != mix(y.index)) return mix(x.index) < mix(y.index);
      return x.index < y.index;
    });
    for (std::size_t i = 1; i < c.size(); ++i)
      if (c[i].block == c[i - 1].block) c[i].rank = c[i - 1].rank + 1;
    std::nth_element(c.begin(), c.begin() + std::ptrdiff_t(params.samples), c.end(),
                     [](const Point& x, const Point& y) {
                       if (x.rank != y.rank) return x.rank < y.rank;
                       if (x.block != y.block) return mix(x.block) < mix(y.block);
                       return x.index < y.index;
                     });
    c.resize(params.samples);
  }
  std::sort(c.begin(), c.end(), [](const Point& x, const Point& y) { return x.index < y.index; });
  PartialSamples out;
  out.points.reserve(c.size());
  for (const Point& k : c) out.points.push_back(points[k.index]);
  if (own) {
    set_targets(out, *own, params);
  } else {
    out.target.assign(std::size_t(params.levels), std::vector<float>(out.points.size(), 1.0f));
  }
  return out;
}

}  // namespace evg::mapper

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

// The linear index of the block of edge `b` cells that holds cell c.
std::uint64_t block_of(const CellIndex& c, int b, const CellIndex& blocks) {
  return std::uint64_t(c.x() / b) +
         std::uint64_t(blocks.x()) *
             (std::uint64_t(c.y() / b) + std::uint64_t(blocks.y()) * std::uint64_t(c.z() / b));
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
        const std::uint64_t block = block_of(c, b, blocks);
        out.push_back({std::uint32_t(s.linear(c)),
                       has_empty_neighbour(g, c, p.empty_log_odds) ? 0u : 1u, block});
      }
  });
  std::vector<Candidate> all;
  for (auto& v : per_slice) all.insert(all.end(), v.begin(), v.end());
  return all;
}

// Keeps at most `samples` candidates, dealt: tier first, then one per block per round (within a
// block and tier a pseudo-random order ranks them), blocks in a fixed shuffled order; what is
// kept is in the order of `cell`.
void deal(std::vector<Candidate>& c, std::size_t samples) {
  if (c.size() <= samples) return;
  std::sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) {
    if (a.tier != b.tier) return a.tier < b.tier;
    if (a.block != b.block) return a.block < b.block;
    if (mix(a.cell) != mix(b.cell)) return mix(a.cell) < mix(b.cell);
    return a.cell < b.cell;
  });
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c[i].tier == c[i - 1].tier && c[i].block == c[i - 1].block) c[i].rank = c[i - 1].rank + 1;
  std::nth_element(c.begin(), c.begin() + std::ptrdiff_t(samples), c.end(),
                   [](const Candidate& a, const Candidate& b) {
                     if (a.tier != b.tier) return a.tier < b.tier;
                     if (a.rank != b.rank) return a.rank < b.rank;
                     if (a.block != b.block) return mix(a.block) < mix(b.block);
                     return a.cell < b.cell;
                   });
  c.resize(samples);
  std::sort(c.begin(), c.end(),
            [](const Candidate& a, const Candidate& b) { return a.cell < b.cell; });
}

}  // namespace

std::vector<Vec3> select_samples(const DenseGrid<float>& partial, const RegisterParams& params) {
  params.validate();
  std::vector<Candidate> c = candidates(partial, params);
  deal(c, params.samples);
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
  const int b = params.spread_cells;
  const CellIndex blocks = (spec.dims.array() + b - 1) / b;
  std::vector<Candidate> c;  // `cell` is the point's index; one tier
  c.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const CellIndex cell = spec.cell_of(points[i]);
    if (spec.contains(cell)) c.push_back({std::uint32_t(i), 0u, block_of(cell, b, blocks)});
  }
  deal(c, params.samples);
  PartialSamples out;
  out.points.reserve(c.size());
  for (const Candidate& k : c) out.points.push_back(points[k.cell]);
  if (own) {
    set_targets(out, *own, params);
  } else {
    out.target.assign(std::size_t(params.levels), std::vector<float>(out.points.size(), 1.0f));
  }
  return out;
}

}  // namespace evg::mapper

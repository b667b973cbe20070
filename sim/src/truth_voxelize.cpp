// The fast voxeliser: triangles binned by z slab, each slab one TBB task that owns its cells
// (no shared writes), candidates from clipping the triangle to the slab and each row.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "evg/sim/truth.hpp"
#include "truth_detail.hpp"

namespace evg::sim {
namespace {

using namespace truth_detail;

// Candidate ranges are widened by this against rounding in clipping [cells]; the exact
// overlap test decides each candidate.
constexpr double kMargin = 1e-7;

std::vector<std::vector<std::uint32_t>> bin_by_slab(const PreparedWorld& prepared,
                                                    const GridSpec& spec) {
  std::vector<std::vector<std::uint32_t>> bins(spec.dims.z());
  for (std::size_t t = 0; t < prepared.triangles.size(); ++t) {
    const auto& v = prepared.triangles[t].v;
    Vec3 lo = v[0].cwiseMin(v[1]).cwiseMin(v[2]), hi = v[0].cwiseMax(v[1]).cwiseMax(v[2]);
    bool outside = false;
    for (int a = 0; a < 3; ++a) outside |= hi[a] < -kMargin || lo[a] > spec.dims[a] + kMargin;
    if (outside) continue;
    const int k0 = std::max(0, int(std::floor(lo.z() - kMargin)));
    const int k1 = std::min(spec.dims.z() - 1, int(std::floor(hi.z() + kMargin)));
    for (int k = k0; k <= k1; ++k) bins[k].push_back(std::uint32_t(t));
  }
  return bins;
}

void index_range(const ClipPolygon& poly, int axis, int dim, int& first, int& last) {
  double lo, hi;
  poly.range(axis, lo, hi);
  first = std::max(0, int(std::floor(lo - kMargin)));
  last = std::min(dim - 1, int(std::floor(hi + kMargin)));
}

// Calls f(i, j) for each cell of slab k the triangle occupies, in row order.
template <class F>
void for_each_occupied_in_slab(const GridTriangle& t, const GridSpec& spec, int k, F&& f) {
  ClipPolygon slab = polygon_of(t);
  slab.clip(2, k - kMargin, k + 1 + kMargin);
  if (slab.n == 0) return;
  int j0, j1;
  index_range(slab, 1, spec.dims.y(), j0, j1);
  for (int j = j0; j <= j1; ++j) {
    ClipPolygon row = slab;
    row.clip(1, j - kMargin, j + 1 + kMargin);
    if (row.n == 0) continue;
    int i0, i1;
    index_range(row, 0, spec.dims.x(), i0, i1);
    for (int i = i0; i <= i1; ++i)
      if (triangle_occupies_cell(t, CellIndex(i, j, k))) f(i, j);
  }
}

struct SlabResult {
  std::vector<std::uint32_t> cells;
  std::vector<std::array<std::uint8_t, 3>> rgb;
  std::size_t surface = 0, interior = 0;
};

struct SlabJob {
  const World& world;
  const GridSpec& spec;
  const TruthParams& params;
  const PreparedWorld& prepared;
  const Interior& interior;
  DenseGrid<std::uint8_t>& flags;

  SlabResult run(int k, const std::vector<std::uint32_t>& bin) const {
    const std::size_t nx = spec.dims.x(), columns = nx * spec.dims.y();
    std::vector<AlbedoSum> sums(columns);
    for (const std::uint32_t t : bin)
      for_each_occupied_in_slab(prepared.triangles[t], spec, k, [&](int i, int j) {
        accumulate_albedo(world, spec, prepared, t, CellIndex(i, j, k), params.albedo_subdivisions,
                          sums[i + nx * j]);
      });
    SlabResult out;
    const std::size_t base = columns * k;
    for (std::size_t col = 0; col < columns; ++col) {
      std::array<std::uint8_t, 3> rgb;
      if (sums[col].w > 0) {
        rgb = cell_rgb(sums[col]);
        ++out.surface;
      } else {
        const int mesh = interior_mesh(interior, col, k);
        if (mesh < 0) continue;
        rgb = to_rgb8(world.materials[world.meshes[mesh].material].colour);
        ++out.interior;
      }
      flags[base + col] |= kTruthOccupied;
      out.cells.push_back(std::uint32_t(base + col));
      out.rgb.push_back(rgb);
    }
    return out;
  }
};

}  // namespace

TruthGrid voxelize(const World& world, const GridSpec& spec) {
  return voxelize(world, spec, TruthParams{});
}

TruthGrid voxelize(const World& world, const GridSpec& spec, const TruthParams& params,
                   const ProgressFn& progress) {
  const PreparedWorld prepared = prepare_world(world, spec, params);
  const Interior interior = find_interior(prepared, spec);
  const auto bins = bin_by_slab(prepared, spec);
  TruthGrid out;
  out.flags = DenseGrid<std::uint8_t>(spec, 0);
  std::vector<SlabResult> slabs(spec.dims.z());
  const SlabJob job{world, spec, params, prepared, interior, out.flags};
  std::size_t done = 0;
  std::mutex progress_mutex;
  tbb::parallel_for(0, spec.dims.z(), [&](int k) {
    slabs[k] = job.run(k, bins[k]);
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress("truth", ++done, std::size_t(spec.dims.z()));
    }
  });
  out.albedo.spec = spec;
  for (auto& slab : slabs) {
    out.albedo.cells.insert(out.albedo.cells.end(), slab.cells.begin(), slab.cells.end());
    out.albedo.rgb.insert(out.albedo.rgb.end(), slab.rgb.begin(), slab.rgb.end());
    out.stats.surface_cells += slab.surface;
    out.stats.interior_cells += slab.interior;
    slab = SlabResult{};
  }
  out.stats.triangles = prepared.triangles.size();
  out.stats.open_solids = prepared.open_solids;
  return out;
}

}  // namespace evg::sim

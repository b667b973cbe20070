// Colour projection: the brick-skipping ray cast against the cell-by-cell ray-walk reference
// on one corridor grid (floor, two side walls, an end wall, 2 cm cells; a sprinkle of stray
// cells in the air, as stereo leaves them) seen by 6 cameras of 320 x 240.
#include <benchmark/benchmark.h>

#include "colour_detail.hpp"
#include "evg/colour/colour.hpp"
#include "evg/views/panorama.hpp"
#include "evg/views/plan_view.hpp"

namespace {

using namespace evg;

struct Corridor {
  DenseGrid<float> grid;
  std::vector<mapper::ColourSource> sources;
};

DenseGrid<float> corridor_grid() {
  GridSpec s;
  s.dims = CellIndex(256, 128, 100);
  s.cell_size = 0.02;
  DenseGrid<float> g(s, -1.0f);
  for (int k = 0; k < s.dims.z(); ++k)
    for (int j = 0; j < s.dims.y(); ++j)
      for (int i = 0; i < s.dims.x(); ++i) {
        const bool wall = j < 3 || j >= s.dims.y() - 3 || i >= s.dims.x() - 3 || k < 2;
        const bool stray =
            (std::size_t(i) * 73856093u ^ std::size_t(j) * 19349663u ^ std::size_t(k) * 83492791u) %
                4096 ==
            0;
        if (wall || stray) g.at(CellIndex(i, j, k)) = 2.0f;
      }
  return g;
}

const Corridor& corridor() {
  static const Corridor c = [] {
    Corridor out{corridor_grid(), {}};
    for (int v = 0; v < 6; ++v) {
      mapper::ColourSource src;
      src.view_id = "v" + std::to_string(v);
      src.camera = CameraModel::ideal(320, 240, 1.0471975512);
      src.T_world_camera =
          make_pose(Vec3(0.4 + 0.3 * v, 1.28, 0.5), 0.3 * (v - 2.5)) * Pose(R_body_optical());
      src.image = ImageU8(320, 240, 3);
      for (std::size_t i = 0; i < src.image.data.size(); ++i)
        src.image.data[i] = std::uint8_t((i * 2654435761u) >> 24);
      out.sources.push_back(std::move(src));
    }
    return out;
  }();
  return c;
}

void BM_ColourFast(benchmark::State& state) {
  mapper::ColourOptions o;
  o.pixel_stride = int(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(mapper::project_colours(corridor().grid, corridor().sources, o));
}
BENCHMARK(BM_ColourFast)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_ColourReference(benchmark::State& state) {
  mapper::ColourOptions o;
  o.pixel_stride = int(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        mapper::project_colours_reference(corridor().grid, corridor().sources, o));
}
BENCHMARK(BM_ColourReference)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_Panorama720x300(benchmark::State& state) {
  const mapper::CellColours cc =
      mapper::project_colours(corridor().grid, corridor().sources, mapper::ColourOptions{});
  const io::SparseColours sc = mapper::to_sparse_colours(cc);
  const mapper::ColouredGrid g(corridor().grid, sc);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        mapper::render_panorama(g, {Vec3(0.5, 1.28, 0.5), 0.0}, mapper::PanoramaOptions{}));
}
BENCHMARK(BM_Panorama720x300)->Unit(benchmark::kMillisecond);

void BM_PlanView(benchmark::State& state) {
  io::SparseColours none;
  none.spec = corridor().grid.spec();
  const mapper::ColouredGrid g(corridor().grid, none);
  for (auto _ : state) benchmark::DoNotOptimize(mapper::render_plan_view(g));
}
BENCHMARK(BM_PlanView)->Unit(benchmark::kMillisecond);

}  // namespace

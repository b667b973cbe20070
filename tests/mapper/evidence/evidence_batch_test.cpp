// Cones added a batch at a time on all cores against the plain one-by-one loop: the same
// grid, bit for bit (each cell's additions and clamps in ray order), whatever the batch size.
#include "evg/evidence/evidence_batch.hpp"

#include <gtest/gtest.h>

#include <random>

#include "evg/evidence/evidence.hpp"

namespace evg::mapper {
namespace {

GridSpec test_grid() {
  GridSpec s;
  s.dims = CellIndex(160, 96, 64);
  s.origin = Vec3(-0.4, -0.96, 0.0);
  return s;
}

// Rays from a few origins towards surfaces 0.5 .. 2.5 m away, many crossing each other; some
// with a second peak; cell_clamp small enough that clamping happens on the crossings.
std::vector<EvidenceRay> crossing_rays(const SensorModel& m, int count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), range(0.5, 2.5);
  std::vector<EvidenceRay> rays;
  for (int n = 0; n < count; ++n) {
    RangedFeature f;
    f.origin_world = Vec3(0.0, 0.3 * (n % 3) - 0.3, 0.6);
    f.direction_world = Vec3(1.0, 0.5 * u(rng), 0.3 * u(rng)).normalized();
    const double r = range(rng);
    f.ranges = {float(r - 0.04), float(r), float(r + 0.04), float(r + 0.5)};
    f.costs = {20.0f, 1.0f, 20.0f, n % 4 == 0 ? 1.5f : 30.0f};
    f.best = 1;
    const std::vector<double> p = n % 4 == 0 ? std::vector<double>{0.05, 0.5, 0.05, 0.4}
                                             : std::vector<double>{0.05, 0.9, 0.05, 0.0};
    rays.push_back(make_evidence_ray(f, p, RayGeometry{554.0, 0.12}, m));
  }
  rays.push_back(EvidenceRay{});  // an empty ray adds nothing
  return rays;
}

TEST(ConeBatch, SameGridAsOneByOne) {
  SensorModel m;
  m.cell_clamp = 1.5;
  const GridSpec spec = test_grid();
  const std::vector<EvidenceRay> rays = crossing_rays(m, 300);
  DenseGrid<float> plain(spec, 0.0f);
  DenseGrid<std::uint8_t> plain_support(spec, 0);
  std::size_t plain_updates = 0;
  for (const EvidenceRay& r : rays) {
    std::vector<CellEvidence> cells;
    rasterise_cone(r, m, spec, cells);
    apply_evidence(plain, cells, float(m.cell_clamp), &plain_support);
    plain_updates += cells.size();
  }
  int clamped = 0;
  for (std::size_t i = 0; i < spec.cell_count(); ++i)
    clamped += std::abs(plain.data()[i]) == float(m.cell_clamp);
  ASSERT_GT(clamped, 0);  // the clamp is exercised
  for (const std::size_t batch : {std::size_t(1), std::size_t(45), rays.size()}) {
    DenseGrid<float> batched(spec, 0.0f);
    DenseGrid<std::uint8_t> support(spec, 0);
    ConeBatchScratch scratch;  // reused across batches, as the map builder does
    std::size_t updates = 0;
    for (std::size_t first = 0; first < rays.size(); first += batch)
      updates += add_cones(batched, rays.data() + first, std::min(batch, rays.size() - first), m,
                           scratch, &support);
    EXPECT_EQ(updates, plain_updates) << "batch " << batch;
    std::size_t differ = 0, support_differ = 0, supported = 0;
    for (std::size_t i = 0; i < spec.cell_count(); ++i) {
      differ += batched.data()[i] != plain.data()[i];
      support_differ += support.data()[i] != plain_support.data()[i];
      supported += support.data()[i] > 0;
    }
    EXPECT_EQ(differ, 0u) << "batch " << batch;
    EXPECT_EQ(support_differ, 0u) << "batch " << batch;
    EXPECT_GT(supported, 0u);
  }
}

}  // namespace
}  // namespace evg::mapper

// voxelize() on analytic shapes with known answers: boxes aligned to cells and not, a rotated
// box against an independent box-box separating-axis count, a sphere between its bounds,
// open surfaces, albedo by area; and the fast voxeliser against the plain reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "evg/core/error.hpp"
#include "evg/sim/scene.hpp"
#include "evg/sim/truth.hpp"
#include "truth_detail.hpp"

namespace evg::sim {
namespace {

Mesh box_mesh(const Vec3& lo, const Vec3& hi, int material = 0, bool solid = true,
              const Mat3& R = Mat3::Identity()) {
  Mesh m;
  m.name = "box";
  m.material = material;
  m.solid = solid;
  const Vec3 centre = 0.5 * (lo + hi);
  for (int n = 0; n < 8; ++n) {
    const Vec3 corner((n & 1) ? hi.x() : lo.x(), (n & 2) ? hi.y() : lo.y(),
                      (n & 4) ? hi.z() : lo.z());
    m.vertices.push_back((centre + R * (corner - centre)).cast<float>());
  }
  // Counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

World world_of(std::vector<Mesh> meshes, std::vector<Vec3> colours = {Vec3(0.5, 0.5, 0.5)}) {
  World w;
  for (std::size_t i = 0; i < colours.size(); ++i) {
    Material mat;
    mat.name = "m" + std::to_string(i);
    mat.colour = colours[i];
    w.materials.push_back(mat);
  }
  w.meshes = std::move(meshes);
  return w;
}

GridSpec grid(int n, double cell, const Vec3& origin = Vec3::Zero()) {
  GridSpec g;
  g.dims = CellIndex(n, n, n);
  g.cell_size = cell;
  g.origin = origin;
  return g;
}

std::size_t occupied(const TruthGrid& t) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.flags.size(); ++i) n += (t.flags[i] & kTruthOccupied) != 0;
  return n;
}

// Cells whose indices lie in [lo, hi) on every axis are occupied, no others.
void expect_block(const TruthGrid& t, const CellIndex& lo, const CellIndex& hi) {
  const GridSpec& g = t.flags.spec();
  for (std::size_t n = 0; n < t.flags.size(); ++n) {
    const CellIndex c = g.cell_of_linear(n);
    const bool inside = (c.array() >= lo.array()).all() && (c.array() < hi.array()).all();
    ASSERT_EQ(inside, (t.flags[n] & kTruthOccupied) != 0) << c.transpose();
  }
  EXPECT_EQ(t.albedo.cells.size(), std::size_t((hi - lo).prod()));
}

TEST(TruthShapes, BoxAlignedToCellsGivesExactlyItsCells) {
  // Float vertices at 0.3 m etc. are not exact; snapping puts them on the planes.
  const GridSpec g = grid(24, 0.1, Vec3(-0.2, 0.1, 0.0));
  const TruthGrid t = voxelize(world_of({box_mesh(Vec3(0.1, 0.6, 0.2), Vec3(1.3, 2.1, 1.1))}), g);
  expect_block(t, CellIndex(3, 5, 2), CellIndex(15, 20, 11));
  EXPECT_EQ(t.stats.surface_cells + t.stats.interior_cells, std::size_t(12 * 15 * 9));
  EXPECT_EQ(t.stats.interior_cells, std::size_t(10 * 13 * 7));
}

TEST(TruthShapes, BoxNotAlignedCoversEveryCellItTouches) {
  const GridSpec g = grid(24, 0.1);
  const TruthGrid t =
      voxelize(world_of({box_mesh(Vec3(0.33, 0.47, 0.21), Vec3(1.52, 2.05, 1.13))}), g);
  expect_block(t, CellIndex(3, 4, 2), CellIndex(16, 21, 12));
}

TEST(TruthShapes, OpenBoxMarksOnlyItsShell) {
  const GridSpec g = grid(24, 0.1);
  const TruthGrid t =
      voxelize(world_of({box_mesh(Vec3(0.3, 0.5, 0.2), Vec3(1.5, 2.0, 1.1), 0, false)}), g);
  EXPECT_EQ(occupied(t), std::size_t(12 * 15 * 9 - 10 * 13 * 7));
  EXPECT_EQ(t.stats.interior_cells, 0u);
  EXPECT_FALSE(t.flags.at(CellIndex(8, 10, 6)) & kTruthOccupied);
  EXPECT_TRUE(t.flags.at(CellIndex(3, 10, 6)) & kTruthOccupied);
}

Mesh quad(double z, bool facing_up, double x0 = 0.25, double x1 = 1.05) {
  Mesh m;
  m.name = "quad";
  m.solid = false;
  m.vertices = {Eigen::Vector3f(x0, 0.25, z), Eigen::Vector3f(x1, 0.25, z),
                Eigen::Vector3f(x1, 1.05, z), Eigen::Vector3f(x0, 1.05, z)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  if (!facing_up)
    for (auto& tri : m.triangles) std::swap(tri[1], tri[2]);
  return m;
}

TEST(TruthShapes, OpenQuadMarksOneLayer) {
  const GridSpec g = grid(16, 0.1);
  // Mid-cell: layer 5. On the boundary z = 0.5: the layer behind it.
  for (const auto& [z, up, layer] :
       {std::tuple{0.55, true, 5}, std::tuple{0.5, true, 4}, std::tuple{0.5, false, 5}}) {
    const TruthGrid t = voxelize(world_of({quad(z, up)}), g);
    EXPECT_EQ(occupied(t), std::size_t(9 * 9)) << z;
    for (int j = 2; j <= 10; ++j)
      for (int i = 2; i <= 10; ++i)
        EXPECT_TRUE(t.flags.at(CellIndex(i, j, layer)) & kTruthOccupied);
  }
}

// Independent count for a rotated box: closed OBB / cell separating-axis test (15 axes).
bool obb_meets_cell(const Vec3& centre, const Mat3& R, const Vec3& half, const Vec3& cell_lo,
                    double s) {
  const Vec3 d = cell_lo + Vec3::Constant(0.5 * s) - centre;
  std::vector<Vec3> axes;
  for (int a = 0; a < 3; ++a) {
    axes.push_back(Vec3::Unit(a));
    axes.push_back(R.col(a));
    for (int b = 0; b < 3; ++b) axes.push_back(Vec3::Unit(a).cross(R.col(b)));
  }
  for (const Vec3& L : axes) {
    if (L.squaredNorm() < 1e-20) continue;
    const double r_cell = 0.5 * s * L.cwiseAbs().sum();
    double r_obb = 0;
    for (int a = 0; a < 3; ++a) r_obb += half[a] * std::abs(L.dot(R.col(a)));
    if (std::abs(L.dot(d)) > r_cell + r_obb) return false;
  }
  return true;
}

TEST(TruthShapes, RotatedBoxMatchesBoxBoxSeparatingAxisCount) {
  const GridSpec g = grid(28, 0.1);
  const Mat3 R = rotation_from_ypr(0.41, -0.27, 0.63);
  const Vec3 lo(0.6, 0.7, 0.8), hi(2.0, 1.9, 1.7), centre = 0.5 * (lo + hi);
  const TruthGrid t = voxelize(world_of({box_mesh(lo, hi, 0, true, R)}), g);
  std::size_t expected = 0;
  for (std::size_t n = 0; n < t.flags.size(); ++n) {
    const CellIndex c = g.cell_of_linear(n);
    const bool meets = obb_meets_cell(centre, R, 0.5 * (hi - lo), c.cast<double>() * 0.1, 0.1);
    expected += meets;
    EXPECT_EQ(meets, (t.flags[n] & kTruthOccupied) != 0) << c.transpose();
  }
  EXPECT_EQ(occupied(t), expected);
  EXPECT_GT(t.stats.interior_cells, 500u);
}

Mesh icosphere(const Vec3& centre, double radius, int subdivisions) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> v = {{-1, p, 0},  {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p},  {0, 1, p},
                         {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& x : v) x.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::vector<Eigen::Vector3i> next;
    auto mid = [&](int a, int b) {
      v.push_back((v[a] + v[b]).normalized());
      return int(v.size()) - 1;  // duplicates are welded by position in the closedness check
    };
    for (const auto& t : f) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.insert(next.end(), {{t[0], ab, ca}, {t[1], bc, ab}, {t[2], ca, bc}, {ab, bc, ca}});
    }
    f = next;
  }
  Mesh m;
  m.name = "sphere";
  for (const auto& x : v) m.vertices.push_back((centre + radius * x).cast<float>());
  m.triangles = f;
  return m;
}

TEST(TruthShapes, SphereLiesBetweenInscribedAndCircumscribedBounds) {
  const GridSpec g = grid(24, 0.1);
  const Vec3 centre(1.21, 1.17, 1.13);
  const double R = 0.8;
  const Mesh sphere = icosphere(centre, R, 2);
  // The polyhedron contains the ball of its smallest face distance, and lies in the ball R.
  double r_in = R;
  for (const auto& tri : sphere.triangles) {
    const Vec3 a = sphere.vertices[tri[0]].cast<double>(),
               b = sphere.vertices[tri[1]].cast<double>(),
               c = sphere.vertices[tri[2]].cast<double>();
    r_in = std::min(r_in, std::abs((b - a).cross(c - a).normalized().dot(a - centre)));
  }
  std::size_t inner = 0, outer = 0;
  for (std::size_t n = 0; n < g.cell_count(); ++n) {
    const Vec3 lo = g.origin + g.cell_of_linear(n).cast<double>() * g.cell_size;
    const Vec3 hi = lo + Vec3::Constant(g.cell_size);
    const Vec3 nearest = centre.cwiseMax(lo).cwiseMin(hi);
    Vec3 farthest;
    for (int a = 0; a < 3; ++a)
      farthest[a] = std::abs(lo[a] - centre[a]) > std::abs(hi[a] - centre[a]) ? lo[a] : hi[a];
    inner += (farthest - centre).norm() < r_in;
    outer += (nearest - centre).norm() < R;
  }
  const TruthGrid t = voxelize(world_of({sphere}), g);
  EXPECT_TRUE(t.stats.open_solids.empty());
  EXPECT_GE(occupied(t), inner);
  EXPECT_LE(occupied(t), outer);
  EXPECT_GT(inner, 1000u);
}

TEST(TruthShapes, AlbedoIsTheAreaWeightedMeanOfTheSurfacesInTheCell) {
  // Two coplanar quads at mid-cell height: red over x in [0, 0.125), blue beyond. Cell i = 1
  // (x in [0.1, 0.2)) is a quarter red.
  Mesh red = quad(0.05, true, 0.0, 0.125), blue = quad(0.05, true, 0.125, 0.3);
  red.material = 0;
  blue.material = 1;
  const GridSpec g = grid(8, 0.1);
  const TruthGrid t = voxelize(world_of({red, blue}, {Vec3(1, 0, 0), Vec3(0, 0, 1)}), g);
  const std::size_t cell = g.linear(CellIndex(1, 5, 0));
  const auto it = std::lower_bound(t.albedo.cells.begin(), t.albedo.cells.end(), cell);
  ASSERT_TRUE(it != t.albedo.cells.end() && *it == cell);
  const auto rgb = t.albedo.rgb[it - t.albedo.cells.begin()];
  EXPECT_EQ(int(rgb[0]), 64);  // 0.25 * 255
  EXPECT_EQ(int(rgb[1]), 0);
  EXPECT_EQ(int(rgb[2]), 191);  // 0.75 * 255
}

TEST(TruthShapes, InteriorCellsTakeTheSolidsBaseColour) {
  const GridSpec g = grid(16, 0.1);
  const TruthGrid t = voxelize(
      world_of({box_mesh(Vec3(0.2, 0.2, 0.2), Vec3(1.2, 1.2, 1.2))}, {Vec3(0.2, 0.4, 1.0)}), g);
  ASSERT_TRUE(std::is_sorted(t.albedo.cells.begin(), t.albedo.cells.end()));
  ASSERT_EQ(t.albedo.cells.size(), occupied(t));
  for (std::size_t n = 0; n < t.albedo.cells.size(); ++n) {
    EXPECT_EQ(int(t.albedo.rgb[n][0]), 51);
    EXPECT_EQ(int(t.albedo.rgb[n][1]), 102);
    EXPECT_EQ(int(t.albedo.rgb[n][2]), 255);
  }
}

TEST(TruthShapes, OpenSolidIsReportedAndNotFilled) {
  Mesh box = box_mesh(Vec3(0.2, 0.2, 0.2), Vec3(1.2, 1.2, 1.2));
  box.name = "leaky";
  box.triangles.pop_back();
  const TruthGrid t = voxelize(world_of({box}), grid(16, 0.1));
  ASSERT_EQ(t.stats.open_solids.size(), 1u);
  EXPECT_EQ(t.stats.open_solids[0], "leaky");
  EXPECT_EQ(t.stats.interior_cells, 0u);
}

// ---- The fast voxeliser against the plain reference ----

void expect_same(const TruthGrid& fast, const TruthGrid& ref) {
  ASSERT_EQ(fast.flags.size(), ref.flags.size());
  for (std::size_t n = 0; n < fast.flags.size(); ++n)
    ASSERT_EQ(int(fast.flags[n]), int(ref.flags[n]))
        << fast.flags.spec().cell_of_linear(n).transpose();
  ASSERT_EQ(fast.albedo.cells, ref.albedo.cells);
  for (std::size_t n = 0; n < fast.albedo.rgb.size(); ++n)
    ASSERT_EQ(fast.albedo.rgb[n], ref.albedo.rgb[n]) << "cell " << fast.albedo.cells[n];
  EXPECT_EQ(fast.stats.surface_cells, ref.stats.surface_cells);
  EXPECT_EQ(fast.stats.interior_cells, ref.stats.interior_cells);
}

// Random triangles; half of their vertices on the half-cell lattice so that faces, edges and
// corners land exactly on cell boundaries (the tie rule's cases).
Mesh soup(std::mt19937& rng, const GridSpec& g, int count) {
  std::uniform_real_distribution<double> u(-0.1, 1.1);
  std::uniform_int_distribution<int> lattice(-2, 2 * g.dims.x() + 2);
  Mesh m;
  m.name = "soup";
  m.solid = false;
  m.material = 1;
  for (int t = 0; t < count; ++t) {
    const bool on_lattice = t % 2 == 0;
    const Vec3 base(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k) {
      Vec3 p = base * g.dims.x() * g.cell_size + Vec3(u(rng), u(rng), u(rng)) * 0.4;
      if (on_lattice) p = Vec3(lattice(rng), lattice(rng), lattice(rng)) * 0.5 * g.cell_size;
      m.vertices.push_back((g.origin + p).cast<float>());
    }
    m.triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
  }
  return m;
}

TEST(TruthFastVsReference, RandomSoupsAndSolids) {
  std::mt19937 rng(2024);
  const GridSpec g = grid(14, 0.1, Vec3(-0.3, 0.2, -0.1));
  World w = world_of({}, {Vec3(0.8, 0.3, 0.2), Vec3(0.1, 0.9, 0.4)});
  w.materials[1].pattern = Pattern::kChecker;
  w.materials[1].scale_m = 0.03;
  w.meshes.push_back(box_mesh(Vec3(0.0, 0.4, 0.0), Vec3(0.7, 1.1, 0.5), 0, true,
                              rotation_from_ypr(0.3, 0.2, -0.1)));
  w.meshes.push_back(icosphere(Vec3(0.55, 0.75, 0.75), 0.35, 1));
  w.meshes.push_back(soup(rng, g, 120));
  const TruthGrid fast = voxelize(w, g), ref = voxelize_reference(w, g);
  EXPECT_GT(fast.stats.interior_cells, 0u);
  EXPECT_GT(fast.stats.surface_cells, 500u);
  expect_same(fast, ref);
}

TEST(TruthFastVsReference, SolidsWithInteriors) {
  const GridSpec g = grid(16, 0.1, Vec3(0.05, -0.02, 0.0));
  World w = world_of({box_mesh(Vec3(0.2, 0.2, 0.1), Vec3(0.9, 1.1, 0.8), 0, true,
                               rotation_from_ypr(0.7, 0.3, 0.2)),
                      icosphere(Vec3(1.15, 1.1, 1.05), 0.4, 2)},
                     {Vec3(0.9, 0.8, 0.1)});
  const TruthGrid fast = voxelize(w, g);
  EXPECT_GT(fast.stats.interior_cells, 100u);
  expect_same(fast, voxelize_reference(w, g));
}

TEST(TruthFastVsReference, AlignedBoxesOnCellBoundaries) {
  const GridSpec g = grid(12, 0.1);
  World w = world_of({box_mesh(Vec3(0.2, 0.2, 0.0), Vec3(0.6, 0.9, 0.4)),
                      box_mesh(Vec3(0.6, 0.2, 0.0), Vec3(1.0, 0.5, 0.7), 0, false)});
  expect_same(voxelize(w, g), voxelize_reference(w, g));
}

TEST(TruthFastVsReference, DeterministicAndProgressReachesTheEnd) {
  std::mt19937 rng(7);
  const GridSpec g = grid(20, 0.1);
  World w = world_of({soup(rng, g, 300)}, {Vec3(0.5, 0.5, 0.5), Vec3(0.2, 0.3, 0.4)});
  std::size_t last = 0, total = 0;
  const TruthGrid a =
      voxelize(w, g, TruthParams{}, [&](const std::string&, std::size_t d, std::size_t n) {
        EXPECT_GT(d, last);
        last = d;
        total = n;
      });
  EXPECT_EQ(last, total);
  expect_same(a, voxelize(w, g));
}

TEST(TruthFastVsReference, DefaultHallwayRegion) {
  // Real materials (procedural patterns) and the scene's own meshes, by a door.
  const Scene scene = load_scene(std::string(EVG_SOURCE_DIR) + "/scenes/hallway.scene");
  GridSpec g = scene.grid;
  g.dims = CellIndex(12, 12, 12);
  g.origin = Vec3(4.78, 1.9, -0.04);
  const TruthGrid fast = voxelize(scene.world, g);
  EXPECT_GT(fast.stats.surface_cells, 50u);
  expect_same(fast, voxelize_reference(scene.world, g));
  // The whole hallway on a coarse grid (8 cm): every solid closed, walls and floor filled.
  GridSpec coarse = scene.grid;
  coarse.dims = CellIndex(128, 128, 32);
  coarse.cell_size = 0.08;
  const TruthGrid full = voxelize(scene.world, coarse);
  EXPECT_TRUE(full.stats.open_solids.empty())
      << full.stats.open_solids.size() << " open solids, first: " << full.stats.open_solids[0];
  EXPECT_GT(full.stats.interior_cells, 200u);
}

TEST(TruthBadInput, NamesTheMeshAndTheField) {
  World w = world_of({box_mesh(Vec3(0.2, 0.2, 0.2), Vec3(0.5, 0.5, 0.5), 3)});
  w.meshes[0].name = "crate";
  try {
    (void)voxelize(w, grid(8, 0.1));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.key().find("crate"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("material"), std::string::npos);
  }
  w.meshes[0].material = 0;
  w.meshes[0].triangles[0][1] = 99;
  EXPECT_THROW((void)voxelize(w, grid(8, 0.1)), InputError);
  TruthParams bad;
  bad.albedo_subdivisions = -1;
  EXPECT_THROW((void)voxelize(world_of({}), grid(8, 0.1), bad), InputError);
  GridSpec no_cells = grid(8, 0.1);
  no_cells.cell_size = 0;
  EXPECT_THROW((void)voxelize(world_of({}), no_cells), InputError);
}

}  // namespace
}  // namespace evg::sim

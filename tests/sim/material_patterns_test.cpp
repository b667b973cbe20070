// Procedural materials: the statistics that matter to stereo, and image sampling.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "evg/core/error.hpp"
#include "evg/sim/scene_noise.hpp"
#include "evg/sim/world.hpp"

namespace evg::sim {
namespace {

const Eigen::Vector2f kNoUv(0, 0);

double grey(const Vec3& c) { return c.mean(); }

struct Stats {
  double mean = 0, sd = 0;
};

Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= double(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / double(v.size()));
  return s;
}

/// Grey levels on a regular grid of a plane through `origin` spanned by du, dv.
std::vector<double> sample(const World& w, const Material& m, const Vec3& origin, const Vec3& du,
                           const Vec3& dv, int n, const Vec3& normal) {
  std::vector<double> out;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      out.push_back(grey(surface_albedo(w, m, origin + i * du + j * dv, normal, kNoUv)));
  return out;
}

/// Root-mean-square difference between points `step` apart along `d`.
double rms_difference(const World& w, const Material& m, const Vec3& d, const Vec3& normal) {
  double sum = 0;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const Vec3 p(0.013 * i, 0.37 + 0.007 * i, 0.71 + 0.011 * i);
    const double a = grey(surface_albedo(w, m, p, normal, kNoUv));
    const double b = grey(surface_albedo(w, m, p + d, normal, kNoUv));
    sum += (a - b) * (a - b);
  }
  return std::sqrt(sum / n);
}

Material make(Pattern p, double scale, double contrast = 1.0) {
  Material m;
  m.name = "m";
  m.pattern = p;
  m.colour = Vec3::Constant(0.2);
  m.colour2 = Vec3::Constant(0.6);
  m.scale_m = scale;
  m.contrast = contrast;
  return m;
}

TEST(Noise, ValueNoiseIsBoundedDeterministicAndContinuous) {
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p(0.37 * i, -1.3 * i, 0.011 * i * i);
    const double v = value_noise(p);
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
    EXPECT_EQ(v, value_noise(p));
    EXPECT_NEAR(v, value_noise(p + Vec3::Constant(1e-6)), 1e-4);
  }
  EXPECT_NE(value_noise(Vec3(0.5, 0.5, 0.5)), value_noise(Vec3(1.5, 0.5, 0.5)));
}

// The four-lane kernel against the scalar reference, bit for bit: negative and integral
// coordinates, lattice-cell edges, and points beyond 2^51 (which take the scalar path).
TEST(Noise, FourLanesEqualTheScalarBitForBit) {
  std::vector<Vec3> points;
  HashRandom r(42);
  for (int i = 0; i < 4000; ++i)
    points.emplace_back(r.uniform(-3e4, 3e4), r.uniform(-50, 50), r.uniform(-1, 1) * r.uniform());
  for (double v : {0.0, -0.0, 1.0, -1.0, 0.5, -1e-300, 2147483647.5, -2147483648.5, 4294967296.0})
    points.emplace_back(v, -v, v + 0.25);
  points.emplace_back(3e15, 1.5, -2.5);  // beyond 2^51
  points.emplace_back(-7e15, 1e16, 0.25);
  while (points.size() % 4) points.emplace_back(0.1, 0.2, 0.3);
  for (std::size_t i = 0; i < points.size(); i += 4) {
    const std::array<Vec3, 4> p{points[i], points[i + 1], points[i + 2], points[i + 3]};
    const std::array<double, 4> v = value_noise4(p);
    for (std::size_t k = 0; k < 4; ++k) ASSERT_EQ(v[k], value_noise(p[k])) << p[k].transpose();
  }
}

// What wood and leaf rely on: the fractal from four-lane octaves is fractal_noise() exactly.
TEST(Noise, FractalFromFourLanesIsTheFractal) {
  HashRandom r(7);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(r.uniform(-500, 500), r.uniform(-500, 500), r.uniform(-5, 5));
    for (int octaves = 1; octaves <= 4; ++octaves) {
      std::array<Vec3, 4> q;
      for (int o = 0; o < 4; ++o) q[std::size_t(o)] = octave_point(p, o);
      ASSERT_EQ(fractal_of(value_noise4(q), octaves), fractal_noise(p, octaves)) << octaves;
    }
  }
}

// The footprint kernel against one point at a time, bit for bit, for every pattern, on a
// face seen from above and on one seen from below (the underside factor).
TEST(Materials, FourFootprintSamplesEqualOneAtATime) {
  World w;
  w.textures.push_back(ImageU8(8, 8, 3));
  for (std::size_t i = 0; i < w.textures[0].data.size(); ++i)
    w.textures[0].data[i] = std::uint8_t(i * 31);
  HashRandom r(3);
  for (Pattern p : {Pattern::kPaint, Pattern::kCarpet, Pattern::kWoodGrain, Pattern::kLeaf,
                    Pattern::kChecker, Pattern::kImage}) {
    Material m = make(p, 0.008, 0.4);
    m.texture = 0;
    m.underside = 0.35;
    m.grain_axis = Vec3(0.6, 0.0, 0.8);
    for (int i = 0; i < 500; ++i) {
      std::array<Vec3, 4> q;
      std::array<Eigen::Vector2f, 4> uv;
      for (std::size_t k = 0; k < 4; ++k) {
        q[k] = Vec3(r.uniform(-20, 20), r.uniform(-20, 20), r.uniform(0, 3));
        uv[k] = Eigen::Vector2f(float(r.uniform(-2, 2)), float(r.uniform(-2, 2)));
      }
      const Vec3 normal = i % 2 ? Vec3(0, 0, -1) : Vec3(0, 1, 0);
      const std::array<Vec3, 4> four = surface_albedo4(w, m, q, normal, uv);
      for (std::size_t k = 0; k < 4; ++k)
        ASSERT_EQ(four[k], surface_albedo(w, m, q[k], normal, uv[k])) << int(p) << " " << k;
    }
  }
}

TEST(Noise, LatticeHashIsUniform) {
  int bins[10] = {};
  for (int x = 0; x < 40; ++x)
    for (int y = 0; y < 40; ++y)
      for (int z = 0; z < 10; ++z) ++bins[int(lattice_hash(x, y, z) * 10)];
  for (int b : bins) EXPECT_NEAR(b, 1600, 160);  // 16000 values, 10 bins: within 4 sigma
}

TEST(Materials, PaintIsFlat) {
  const World w;
  Material m = make(Pattern::kPaint, 0.01);
  const auto s =
      stats(sample(w, m, Vec3(0, 0, 1), Vec3(0.01, 0, 0), Vec3(0, 0.01, 0), 40, Vec3::UnitZ()));
  EXPECT_NEAR(s.sd, 0.0, 1e-12);
  EXPECT_NEAR(s.mean, 0.2, 1e-12);
}

TEST(Materials, CarpetHasFineContrast) {
  const World w;
  const Material m = make(Pattern::kCarpet, 0.004);
  const auto s =
      stats(sample(w, m, Vec3(0, 0, 0), Vec3(0.003, 0, 0), Vec3(0, 0.003, 0), 60, Vec3::UnitZ()));
  EXPECT_GT(s.sd, 0.04);  // visible speckle (over 10 grey levels)
  // Fine: points 2 cm apart are as different as random pairs; 0.3 mm apart nearly equal.
  EXPECT_GT(rms_difference(w, m, Vec3(0.02, 0, 0), Vec3::UnitZ()), 1.2 * s.sd);
  EXPECT_LT(rms_difference(w, m, Vec3(0.0003, 0, 0), Vec3::UnitZ()), 0.3 * s.sd);
}

TEST(Materials, ContrastZeroGivesTheBaseColour) {
  const World w;
  const Material m = make(Pattern::kCarpet, 0.004, 0.0);
  const auto s =
      stats(sample(w, m, Vec3(0, 0, 0), Vec3(0.003, 0, 0), Vec3(0, 0.003, 0), 20, Vec3::UnitZ()));
  EXPECT_NEAR(s.sd, 0.0, 1e-12);
}

TEST(Materials, WoodGrainIsLowContrastAndRunsAlongItsAxis) {
  const World w;
  const Material m = make(Pattern::kWoodGrain, 0.008, 0.35);
  const Vec3 normal = Vec3::UnitY();  // a door in an x-z wall
  const auto s =
      stats(sample(w, m, Vec3(1, 0.5, 0.2), Vec3(0.004, 0, 0), Vec3(0, 0, 0.02), 50, normal));
  EXPECT_GT(s.sd, 0.01);  // some texture
  EXPECT_LT(s.sd, 0.06);  // but low contrast (under 16 grey levels)
  const double across = rms_difference(w, m, Vec3(0.01, 0, 0), normal);
  const double along = rms_difference(w, m, Vec3(0, 0, 0.01), normal);
  EXPECT_GT(across, 2.5 * along);  // stretched along the vertical grain
}

TEST(Materials, LeavesAreMottledAndDarkBelow) {
  const World w;
  Material m = make(Pattern::kLeaf, 0.01);
  m.underside = 0.35;
  const auto top = stats(
      sample(w, m, Vec3(0, 0, 1), Vec3(0.005, 0, 0), Vec3(0, 0.005, 0), 40, Vec3(0.2, 0, 0.98)));
  const auto below = stats(
      sample(w, m, Vec3(0, 0, 1), Vec3(0.005, 0, 0), Vec3(0, 0.005, 0), 40, Vec3(0.2, 0, -0.98)));
  EXPECT_GT(top.sd, 0.02);
  EXPECT_NEAR(below.mean / top.mean, 0.35, 1e-9);
  const Vec3 side = surface_albedo(w, m, Vec3(0, 0, 1), Vec3::UnitX(), kNoUv);
  EXPECT_GT(grey(side), 0.9 * grey(surface_albedo(w, m, Vec3(0, 0, 1), Vec3::UnitZ(), kNoUv)));
}

TEST(Materials, CheckerAlternates) {
  const World w;
  const Material m = make(Pattern::kChecker, 0.1);
  const double a = grey(surface_albedo(w, m, Vec3(0.05, 0.05, 0.05), Vec3::UnitZ(), kNoUv));
  const double b = grey(surface_albedo(w, m, Vec3(0.15, 0.05, 0.05), Vec3::UnitZ(), kNoUv));
  const double c = grey(surface_albedo(w, m, Vec3(0.15, 0.15, 0.05), Vec3::UnitZ(), kNoUv));
  EXPECT_DOUBLE_EQ(a, 0.2);
  EXPECT_DOUBLE_EQ(b, 0.6);
  EXPECT_DOUBLE_EQ(c, 0.2);
}

TEST(Materials, ImageIsSampledBilinearlyWithWrap) {
  World w;
  ImageU8 img(2, 2, 3, 0);
  // Rows top to bottom: [0, 100], [200, 50] (grey).
  const std::uint8_t v[4] = {0, 100, 200, 50};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x)
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = v[y * 2 + x];
  w.textures.push_back(img);
  Material m = make(Pattern::kImage, 0.01);
  m.texture = 0;
  auto at = [&](float u, float vv) {
    return grey(surface_albedo(w, m, Vec3::Zero(), Vec3::UnitZ(), Eigen::Vector2f(u, vv)));
  };
  // uv (0, 0) is the bottom-left corner: texel centres at u, v = 0.25 and 0.75.
  EXPECT_NEAR(at(0.25f, 0.75f), 0.0, 1e-6);
  EXPECT_NEAR(at(0.75f, 0.75f), 100 / 255.0, 1e-6);
  EXPECT_NEAR(at(0.25f, 0.25f), 200 / 255.0, 1e-6);
  EXPECT_NEAR(at(0.5f, 0.5f), 87.5 / 255.0, 1e-6);
  EXPECT_NEAR(at(1.25f, 0.75f), at(0.25f, 0.75f), 1e-6);  // repeats
  EXPECT_NEAR(at(0.0f, 0.75f), 50 / 255.0, 1e-6);         // wraps between the edge texels
}

TEST(Materials, ValidateNamesTheField) {
  Material m = make(Pattern::kPaint, 0.01);
  EXPECT_NO_THROW(m.validate());
  m.contrast = 2;
  try {
    m.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "contrast");
  }
}

}  // namespace
}  // namespace evg::sim

// Procedural solid textures: each pattern is a function of the world point, so a surface's
// colour does not depend on how it was triangulated and the truth sees the rendered albedo.
#include <algorithm>
#include <array>
#include <cmath>

#include "evg/core/error.hpp"
#include "evg/sim/scene_noise.hpp"
#include "evg/sim/world.hpp"

namespace evg::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586;
const Vec3 kWoodCentre(-31.7, -23.3, 11.9);  // far away: rings look like near-straight streaks

double clamp01(double t) { return std::min(1.0, std::max(0.0, t)); }

/// Mix of the two colours: t = 0 gives `colour`, contrast scales the swing towards colour2.
Vec3 blend(const Material& m, double t) {
  return m.colour + (m.contrast * clamp01(t)) * (m.colour2 - m.colour);
}

/// Carpet: one octave of millimetre noise, spread out so single tufts stand apart. A finer
/// octave would fall below the pixel footprint at the rig's ranges: only cost, no texture.
double carpet_of(double noise) { return 0.5 + 2.0 * (noise - 0.5); }

double carpet(const Vec3& p, double scale) { return carpet_of(value_noise(p / scale)); }

/// Wood: rings around a distant axis parallel to the grain, wobbled by noise that is
/// stretched along the grain, plus fine fibres; reads as long, slightly wavy streaks.
/// Where one point reads its noise: the ring radius, the ring's stretched point, the fibre's.
struct WoodPoint {
  double r;
  Vec3 stretched, fibre;
};

/// The rings' centre seen across the grain: the same for every point of a material.
Vec3 wood_centre_across(const Vec3& axis) { return kWoodCentre - kWoodCentre.dot(axis) * axis; }

WoodPoint wood_point(const Vec3& p, const Vec3& axis, double scale, const Vec3& c_across) {
  const double along = p.dot(axis);
  const Vec3 across = p - along * axis;
  return {(across - c_across).norm(), across / (4.0 * scale) + axis * (along / (48.0 * scale)),
          across / (0.4 * scale) + axis * (along / (12.0 * scale))};
}

/// The grain from the ring radius, the ring's three-octave noise and the fibre's noise.
double wood_of(double r, double scale, double ring_noise, double fibre_noise) {
  const double ring = r / scale + 2.5 * ring_noise;
  const double streak = 0.5 + 0.5 * std::sin(kTwoPi * ring);
  return 0.75 * streak * streak + 0.25 * fibre_noise;
}

double wood(const Vec3& p, const Vec3& axis, double scale) {
  const WoodPoint w = wood_point(p, axis, scale, wood_centre_across(axis));
  // The ring's three octaves and the fibre in one four-lane call.
  const std::array<double, 4> n =
      value_noise4({octave_point(w.stretched, 0), octave_point(w.stretched, 1),
                    octave_point(w.stretched, 2), w.fibre});
  return wood_of(w.r, scale, fractal_of(n, 3), n[3]);
}

/// wood() at four points (a pixel's footprint samples), each lane its arithmetic in its order:
/// the four divisions, roots and noise lookups of a stage overlap instead of waiting in turn.
std::array<double, 4> wood4(const std::array<Vec3, 4>& p, const Vec3& axis, double scale) {
  const Vec3 c_across = wood_centre_across(axis);
  std::array<Vec3, 4> octave[3], fibre;
  std::array<double, 4> r;
  for (std::size_t k = 0; k < 4; ++k) {
    const WoodPoint w = wood_point(p[k], axis, scale, c_across);
    r[k] = w.r;
    for (int o = 0; o < 3; ++o) octave[o][k] = octave_point(w.stretched, o);
    fibre[k] = w.fibre;
  }
  const std::array<double, 4> n0 = value_noise4(octave[0]), n1 = value_noise4(octave[1]),
                              n2 = value_noise4(octave[2]), nf = value_noise4(fibre);
  std::array<double, 4> out;
  for (std::size_t k = 0; k < 4; ++k)
    out[k] = wood_of(r[k], scale, fractal_of({n0[k], n1[k], n2[k], 0.0}, 3), nf[k]);
  return out;
}

double leaf(const Vec3& p, double scale) {
  const Vec3 q = p / scale;
  return fractal_of(value_noise4({octave_point(q, 0), octave_point(q, 1), octave_point(q, 2),
                                  octave_point(q, 2)}),
                    3);
}

std::array<double, 4> leaf4(const std::array<Vec3, 4>& p, double scale) {
  std::array<Vec3, 4> octave[3];
  for (std::size_t k = 0; k < 4; ++k) {
    const Vec3 q = p[k] / scale;
    for (int o = 0; o < 3; ++o) octave[o][k] = octave_point(q, o);
  }
  const std::array<double, 4> n0 = value_noise4(octave[0]), n1 = value_noise4(octave[1]),
                              n2 = value_noise4(octave[2]);
  std::array<double, 4> out;
  for (std::size_t k = 0; k < 4; ++k) out[k] = fractal_of({n0[k], n1[k], n2[k], 0.0}, 3);
  return out;
}

std::array<double, 4> carpet4(const std::array<Vec3, 4>& p, double scale) {
  const std::array<double, 4> n =
      value_noise4({p[0] / scale, p[1] / scale, p[2] / scale, p[3] / scale});
  std::array<double, 4> out;
  for (std::size_t k = 0; k < 4; ++k) out[k] = carpet_of(n[k]);
  return out;
}

double checker(const Vec3& p, double scale) {
  const Vec3 q = (p / scale).array().floor();
  const auto parity = std::int64_t(q.x()) + std::int64_t(q.y()) + std::int64_t(q.z());
  return (parity & 1) ? 1.0 : 0.0;
}

/// Bilinear, wrapping (repeat) texel lookup; uv (0, 0) is the bottom-left of the image.
Vec3 sample_texture(const ImageU8& image, const Eigen::Vector2f& uv) {
  const double x = double(uv.x()) * image.width - 0.5;
  const double y = (1.0 - double(uv.y())) * image.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  auto wrap = [](long v, int n) { return int(((v % n) + n) % n); };
  Vec3 out = Vec3::Zero();
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2; ++dx) {
      const int xi = wrap(long(fx) + dx, image.width), yi = wrap(long(fy) + dy, image.height);
      const double w = (dx ? tx : 1.0 - tx) * (dy ? ty : 1.0 - ty);
      Vec3 texel;
      for (int c = 0; c < 3; ++c) texel[c] = image.at(xi, yi, std::min(c, image.channels - 1));
      out += w * texel;
    }
  }
  return out / 255.0;
}

Vec3 pattern_albedo(const World& world, const Material& m, const Vec3& p,
                    const Eigen::Vector2f& uv) {
  switch (m.pattern) {
    case Pattern::kPaint:
      return m.colour;
    case Pattern::kCarpet:
      return blend(m, carpet(p, m.scale_m));
    case Pattern::kWoodGrain:
      return blend(m, wood(p, m.grain_axis, m.scale_m));
    case Pattern::kLeaf:
      return blend(m, leaf(p, m.scale_m));
    case Pattern::kChecker:
      return blend(m, checker(p, m.scale_m));
    case Pattern::kImage:
      if (m.texture >= 0 && std::size_t(m.texture) < world.textures.size() &&
          !world.textures[std::size_t(m.texture)].empty())
        return sample_texture(world.textures[std::size_t(m.texture)], uv);
      return m.colour;
  }
  return m.colour;
}

/// A face seen from below (its normal pointing down) takes the material's underside factor.
Vec3 seen_from(const Material& m, const Vec3& normal_world, Vec3 c) {
  // A small tolerance keeps vertical faces (normal z ~ 0 up to rounding) on the lit side.
  if (normal_world.z() < -0.1) c *= m.underside;
  return c;
}

void check_colour(const Vec3& c, const char* key) {
  if (!(c.minCoeff() >= 0.0 && c.maxCoeff() <= 1.0))
    throw InputError("material", 0, key, "colour channels must be in [0, 1]");
}

}  // namespace

void Material::validate() const {
  if (name.empty()) throw InputError("material", 0, "name", "must not be empty");
  check_colour(colour, "colour");
  check_colour(colour2, "colour2");
  if (!(scale_m > 1e-5 && scale_m < 100.0))
    throw InputError("material", 0, "scale_m", "must be in (0.00001, 100) m");
  if (!(contrast >= 0.0 && contrast <= 1.0))
    throw InputError("material", 0, "contrast", "must be in [0, 1]");
  if (!(underside >= 0.0 && underside <= 1.0))
    throw InputError("material", 0, "underside", "must be in [0, 1]");
  if (!(std::abs(grain_axis.norm() - 1.0) < 1e-6))
    throw InputError("material", 0, "grain_axis", "must be a unit vector");
  if (pattern == Pattern::kImage && texture < 0)
    throw InputError("material", 0, "texture", "an image material needs a texture");
}

Vec3 surface_albedo(const World& world, const Material& m, const Vec3& p_world,
                    const Vec3& normal_world, const Eigen::Vector2f& uv) {
  return seen_from(m, normal_world, pattern_albedo(world, m, p_world, uv));
}

std::array<Vec3, 4> surface_albedo4(const World& world, const Material& m,
                                    const std::array<Vec3, 4>& p_world, const Vec3& normal_world,
                                    const std::array<Eigen::Vector2f, 4>& uv) {
  std::array<double, 4> t;
  switch (m.pattern) {
    case Pattern::kCarpet:
      t = carpet4(p_world, m.scale_m);
      break;
    case Pattern::kWoodGrain:
      t = wood4(p_world, m.grain_axis, m.scale_m);
      break;
    case Pattern::kLeaf:
      t = leaf4(p_world, m.scale_m);
      break;
    default: {
      std::array<Vec3, 4> out;
      for (std::size_t k = 0; k < 4; ++k)
        out[k] = surface_albedo(world, m, p_world[k], normal_world, uv[k]);
      return out;
    }
  }
  std::array<Vec3, 4> out;
  for (std::size_t k = 0; k < 4; ++k) out[k] = seen_from(m, normal_world, blend(m, t[k]));
  return out;
}

}  // namespace evg::sim

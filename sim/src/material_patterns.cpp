// Procedural solid textures: each pattern is a function of the world point, so a surface's
// colour does not depend on how it was triangulated and the truth sees the rendered albedo.
#include <algorithm>
#include <cmath>

#include "evg/core/error.hpp"
#include "evg/sim/scene_noise.hpp"
#include "evg/sim/world.hpp"

namespace evg::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586;

double clamp01(double t) { return std::min(1.0, std::max(0.0, t)); }

/// Mix of the two colours: t = 0 gives `colour`, contrast scales the swing towards colour2.
Vec3 blend(const Material& m, double t) {
  return m.colour + (m.contrast * clamp01(t)) * (m.colour2 - m.colour);
}

/// Carpet: one octave of millimetre noise, spread out so single tufts stand apart. A finer
/// octave would fall below the pixel footprint at the rig's ranges: only cost, no texture.
double carpet(const Vec3& p, double scale) { return 0.5 + 2.0 * (value_noise(p / scale) - 0.5); }

/// Wood: rings around a distant axis parallel to the grain, wobbled by noise that is
/// stretched along the grain, plus fine fibres; reads as long, slightly wavy streaks.
double wood(const Vec3& p, const Vec3& axis, double scale) {
  const double along = p.dot(axis);
  const Vec3 across = p - along * axis;
  const Vec3 centre(-31.7, -23.3, 11.9);  // far away: rings look like near-straight streaks
  const Vec3 c_across = centre - centre.dot(axis) * axis;
  const double r = (across - c_across).norm();
  const Vec3 stretched = across / (4.0 * scale) + axis * (along / (48.0 * scale));
  const double ring = r / scale + 2.5 * fractal_noise(stretched, 3);
  const double streak = 0.5 + 0.5 * std::sin(kTwoPi * ring);
  const Vec3 fibre_p = across / (0.4 * scale) + axis * (along / (12.0 * scale));
  return 0.75 * streak * streak + 0.25 * value_noise(fibre_p);
}

double leaf(const Vec3& p, double scale) { return fractal_noise(p / scale, 3); }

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
  Vec3 c = pattern_albedo(world, m, p_world, uv);
  // A small tolerance keeps vertical faces (normal z ~ 0 up to rounding) on the lit side.
  if (normal_world.z() < -0.1) c *= m.underside;
  return c;
}

}  // namespace evg::sim

#include "evg/sim/world.hpp"

#include <cmath>

namespace evg::sim {

int World::material_index(const std::string& name) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return int(i);
  return -1;
}

std::size_t World::triangle_count() const {
  std::size_t n = 0;
  for (const auto& m : meshes) n += m.triangles.size();
  return n;
}

// First version: paint and checker only; the procedural patterns replace this.
Vec3 surface_albedo(const World& world, const Material& m, const Vec3& p, const Vec3& normal,
                    const Eigen::Vector2f& uv) {
  (void)world;
  (void)uv;
  Vec3 c = m.colour;
  if (m.pattern == Pattern::kChecker) {
    const Eigen::Vector3i q = (p / m.scale_m).array().floor().cast<int>();
    if ((q.x() + q.y() + q.z()) & 1) c = m.colour2;
  }
  if (normal.z() < -0.5) c *= m.underside;
  return c;
}

}  // namespace evg::sim

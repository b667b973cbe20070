#include "evg/sim/world.hpp"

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

}  // namespace evg::sim

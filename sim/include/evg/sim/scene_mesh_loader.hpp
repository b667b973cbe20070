#pragma once
// Triangle meshes from model files (OBJ, glTF, PLY and whatever else assimp reads), with
// their materials and diffuse image textures. Assimp stays inside the .cpp file.
#include <string>
#include <vector>

#include "evg/sim/world.hpp"

namespace evg::sim {

/// How a model file is placed in the world.
struct ModelPlacement {
  Pose T_world_model = Pose::Identity();
  double scale = 1.0;  ///< uniform, applied in the model frame before the pose
  bool y_up = false;   ///< the file is y-up (glTF, many OBJ exporters): turn +y to +z first
};

/// A model's meshes with materials and textures of its own (indices local to this struct:
/// Mesh::material into `materials`, Material::texture into `textures`).
struct LoadedModel {
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<ImageU8> textures;
};

/// Loads a model; texture paths in it resolve against the model file's directory. Each mesh
/// is `solid` when closed (is_closed()). Throws evg::IoError naming the model or texture path.
[[nodiscard]] LoadedModel load_model(const std::string& path, const ModelPlacement& placement);

}  // namespace evg::sim

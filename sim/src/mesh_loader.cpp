#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>

#include "evg/core/error.hpp"
#include "evg/io/image_io.hpp"
#include "evg/sim/scene_mesh_loader.hpp"
#include "evg/sim/scene_solids.hpp"

namespace evg::sim {
namespace {

namespace fs = std::filesystem;

/// Diffuse colour and texture of one assimp material; textures load once per path.
Material convert_material(const aiMaterial& source, const fs::path& model_dir,
                          const std::string& model_path, LoadedModel& model,
                          std::vector<std::string>& texture_paths) {
  Material m;
  m.name = source.GetName().length > 0 ? source.GetName().C_Str() : "default";
  aiColor3D diffuse(0.7f, 0.7f, 0.7f);
  source.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
  m.colour = Vec3(diffuse.r, diffuse.g, diffuse.b).cwiseMax(0.0).cwiseMin(1.0);
  aiString texture;
  if (source.GetTextureCount(aiTextureType_DIFFUSE) == 0 ||
      source.GetTexture(aiTextureType_DIFFUSE, 0, &texture) != AI_SUCCESS)
    return m;
  const std::string name = texture.C_Str();
  if (!name.empty() && name[0] == '*')
    throw IoError(model_path, "embedded textures are not supported; use an image file");
  const fs::path texture_path = (model_dir / name).lexically_normal();
  if (!fs::exists(texture_path)) throw IoError(texture_path.string(), "texture file not found");
  m.pattern = Pattern::kImage;
  for (std::size_t i = 0; i < texture_paths.size(); ++i)
    if (texture_paths[i] == texture_path.string()) m.texture = int(i);
  if (m.texture < 0) {
    model.textures.push_back(io::read_image_u8(texture_path.string()));
    texture_paths.push_back(texture_path.string());
    m.texture = int(model.textures.size() - 1);
  }
  return m;
}

Mesh convert_mesh(const aiMesh& source, const ModelPlacement& placement) {
  Mesh mesh;
  mesh.name = source.mName.C_Str();
  mesh.material = int(source.mMaterialIndex);
  Pose T = placement.T_world_model;
  if (placement.y_up) T = T * Pose(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));
  for (unsigned i = 0; i < source.mNumVertices; ++i) {
    const aiVector3D& v = source.mVertices[i];
    mesh.vertices.push_back((T * (placement.scale * Vec3(v.x, v.y, v.z))).cast<float>());
  }
  if (source.HasTextureCoords(0))
    for (unsigned i = 0; i < source.mNumVertices; ++i)
      mesh.uvs.emplace_back(source.mTextureCoords[0][i].x, source.mTextureCoords[0][i].y);
  for (unsigned f = 0; f < source.mNumFaces; ++f) {
    const aiFace& face = source.mFaces[f];
    if (face.mNumIndices == 3)  // points and lines carry no surface
      mesh.triangles.emplace_back(int(face.mIndices[0]), int(face.mIndices[1]),
                                  int(face.mIndices[2]));
  }
  mesh.solid = is_closed(mesh);
  return mesh;
}

/// A NaN or infinite vertex is refused naming the file, the mesh and the vertex. Checked on the
/// file as read: joining identical vertices would silently merge a NaN one into another.
void check_finite_vertices(const aiScene& scene, const std::string& path) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D& v = mesh.mVertices[i];
      if (std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) continue;
      throw InputError(path, 0,
                       "mesh '" + std::string(mesh.mName.C_Str()) + "' vertex " + std::to_string(i),
                       "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " +
                           std::to_string(v.z) + ") is not finite");
    }
  }
}

}  // namespace

LoadedModel load_model(const std::string& path, const ModelPlacement& placement) {
  if (!fs::exists(path)) throw IoError(path, "model file not found");
  if (!(placement.scale > 0.0)) throw InputError("", 0, "scale", "must be positive");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0)
    throw IoError(path, std::string("cannot read model: ") + importer.GetErrorString());
  check_finite_vertices(*scene, path);
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr)
    throw IoError(path, std::string("cannot read model: ") + importer.GetErrorString());
  LoadedModel model;
  std::vector<std::string> texture_paths;
  const fs::path dir = fs::path(path).parent_path();
  for (unsigned i = 0; i < scene->mNumMaterials; ++i)
    model.materials.push_back(
        convert_material(*scene->mMaterials[i], dir, path, model, texture_paths));
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    Mesh mesh = convert_mesh(*scene->mMeshes[i], placement);
    if (!mesh.triangles.empty()) model.meshes.push_back(std::move(mesh));
  }
  if (model.meshes.empty()) throw IoError(path, "model has no triangles");
  if (model.materials.empty()) model.materials.push_back(Material{"default"});
  return model;
}

}  // namespace evg::sim

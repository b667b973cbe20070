#pragma once
// The synthetic world as triangles with materials: what the scene parser builds and what the
// renderer and the truth voxeliser consume. World frame: z up, metres (docs/conventions.md).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "evg/core/image.hpp"
#include "evg/core/pose.hpp"

namespace evg::sim {

/// Surface patterns; the ones that matter to stereo come from the Moravec report's hallway.
enum class Pattern {
  kPaint,      ///< plain colour: blank painted wall (no texture for stereo without the projector)
  kCarpet,     ///< grey-noise carpet: fine random speckle
  kWoodGrain,  ///< low-contrast wood grain: stretched noise rings along one axis
  kLeaf,       ///< plant leaf: mottled green, dark on faces whose normal points down
  kChecker,    ///< checkerboard (calibration and tests)
  kImage,      ///< image texture sampled by per-vertex uv
};

struct Material {
  std::string name;  ///< unique; used for per-material scores
  Pattern pattern = Pattern::kPaint;
  Vec3 colour{0.7, 0.7, 0.7};   ///< base albedo, linear [0, 1] per channel
  Vec3 colour2{0.5, 0.5, 0.5};  ///< second colour of the pattern
  double scale_m = 0.01;        ///< feature size of the pattern [m]
  double contrast = 1.0;        ///< 0: flat base colour .. 1: full pattern
  double underside = 1.0;       ///< albedo factor on faces whose normal points down (leaves)
  int texture = -1;             ///< kImage: index into World::textures
  Vec3 grain_axis{0, 0, 1};     ///< kWoodGrain: direction the grain runs (unit)

  /// Throws evg::InputError (file "material", key = the field) for a bad field.
  void validate() const;
};

struct Mesh {
  std::string name;
  int material = 0;                        ///< index into World::materials
  bool solid = true;                       ///< closed: its interior is occupied in the truth
  int object = -1;                         ///< index into World::objects; -1: none
  std::vector<Eigen::Vector3f> vertices;   ///< world frame [m]
  std::vector<Eigen::Vector3i> triangles;  ///< counter-clockwise seen from outside
  std::vector<Eigen::Vector2f> uvs;        ///< per vertex; empty unless image-textured
                                           ///< (u right, v up from the image's bottom row)
};

struct Light {
  Vec3 position{0, 0, 2.4};  ///< world [m]
  Vec3 colour{1, 1, 1};      ///< linear RGB
  double intensity = 4.0;    ///< radiant intensity; irradiance = intensity * cos / r^2
};

/// The rig's textured-light projector: a mottled pattern cast from a point on the rig.
struct ProjectorParams {
  bool enabled = true;
  Pose T_rig_projector = Pose::Identity();  ///< optical frame (z forward) in the rig frame
  double hfov_rad = 1.4;                    ///< [rad]
  double vfov_rad = 1.2;                    ///< [rad]
  double intensity = 3.0;                   ///< same units as Light::intensity
  int pattern_px = 1024;                    ///< pattern resolution across the horizontal field
  double blob_px = 2.0;                     ///< mottle feature size in pattern pixels
  std::uint64_t seed = 7;                   ///< pattern seed
  /// Throws evg::InputError (file "projector", key = the field) for a bad field.
  void validate() const;
};

struct World {
  std::vector<Material> materials;
  std::vector<ImageU8> textures;
  std::vector<Mesh> meshes;
  /// The scene's objects by name: a mesh's instance. A wall's segments, a plant's pot, stem
  /// and leaves and a model file's meshes are one object each; instance images store
  /// object index + 1 (0: no object).
  std::vector<std::string> objects;
  std::vector<Light> lights;
  double ambient = 0.15;           ///< ambient fraction of albedo (no shadows)
  Vec3 background{0.0, 0.0, 0.0};  ///< colour of rays that hit nothing

  [[nodiscard]] int material_index(const std::string& name) const;  ///< -1 if absent
  [[nodiscard]] std::size_t triangle_count() const;
};

/// Albedo of a surface point (solid procedural texture, or image by uv). Shared by the
/// renderer and the truth so that the truth's cell colours are the rendered colours.
/// Pure and thread-safe. `normal_world` is the normal of the face as seen (for thin or
/// two-sided surfaces pass the one facing the viewer): faces whose normal points down
/// (z < 0) get `Material::underside`. Image texels are read as linear values / 255.
[[nodiscard]] Vec3 surface_albedo(const World& world, const Material& m, const Vec3& p_world,
                                  const Vec3& normal_world, const Eigen::Vector2f& uv);

/// surface_albedo() at four points of one face (a pixel's footprint samples), equal to it
/// bit for bit at each; the noise of the four is computed side by side.
[[nodiscard]] std::array<Vec3, 4> surface_albedo4(const World& world, const Material& m,
                                                  const std::array<Vec3, 4>& p_world,
                                                  const Vec3& normal_world,
                                                  const std::array<Eigen::Vector2f, 4>& uv);

}  // namespace evg::sim

#pragma once
// Ray-traced rendering of a World with Embree (kept out of this header). docs/rendering.md
// describes the shading model, the projector and the camera response.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "evg/core/camera.hpp"
#include "evg/core/image.hpp"
#include "evg/io/dataset.hpp"
#include "evg/sim/world.hpp"

namespace evg::sim {

/// One camera to render: its true model (with distortion), true pose and imperfections.
struct RenderCamera {
  CameraModel model;
  Pose T_world_camera = Pose::Identity();
  io::CameraImperfections imperfections;
  std::uint64_t noise_seed = 0;  ///< sensor noise stream for this image
};

struct RenderedImages {
  ImageU8 textured;   ///< lit with the projector (for matching); empty if not asked
  ImageU8 plain;      ///< regular light only (for colouring and learning)
  ImageF depth;       ///< z-depth along the optical axis [m]; 0 where nothing was hit
  ImageU8 material;   ///< material id per pixel, 255 where nothing was hit
  ImageU16 instance;  ///< World::objects index + 1 per pixel, 0 where no object was hit
};

/// The images before the camera response: linear RGB irradiance times albedo, unclamped.
struct LinearImages {
  ImageF textured;    ///< 3 channels; empty without a projector pose
  ImageF plain;       ///< 3 channels
  ImageF depth;       ///< 1 channel, z-depth [m], 0 = miss
  ImageU8 material;   ///< 1 channel, 255 = miss
  ImageU16 instance;  ///< 1 channel, object index + 1, 0 = miss
};

struct RayHit {
  double distance = 0;   ///< along the unit ray [m]
  Vec3 normal{0, 0, 1};  ///< unit normal of the triangle by its winding (outward if CCW outside)
  int mesh = -1;
  int triangle = -1;
};

struct RenderSettings {
  int albedo_samples = 4;  ///< texture samples over each pixel's footprint: 1 or 4 (1 = point)
  bool packets = true;     ///< Embree ray packets (false: the single-ray path, for comparison)
  void validate(const std::string& where = "render") const;  ///< throws evg::InputError
};

class Renderer {
 public:
  /// Builds the BVH; the world must outlive this. Throws evg::InputError for a mesh whose
  /// material or vertex indices are out of range, evg::Error if Embree reports an error.
  explicit Renderer(const World& world, const RenderSettings& settings = {});
  /// A temporary world would dangle: keep the world alive beside the renderer.
  Renderer(const World&& world, const RenderSettings& settings = {}) = delete;
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders one camera. `T_world_projector` is the projector's pose for the textured image
  /// (nullopt: no textured image). Deterministic for the same inputs. The plain image's noise
  /// uses `camera.noise_seed`, the textured image's a stream derived from it.
  [[nodiscard]] RenderedImages render(const RenderCamera& camera,
                                      const std::optional<Pose>& T_world_projector,
                                      const ProjectorParams& projector) const;

  /// The linear images render() applies the camera response to; TBB over pixel tiles.
  [[nodiscard]] LinearImages render_linear(const CameraModel& model, const Pose& T_world_camera,
                                           const std::optional<Pose>& T_world_projector,
                                           const ProjectorParams& projector) const;

  /// Plain reference of render_linear(): one thread, one ray at a time (rtcIntersect1,
  /// rtcOccluded1), no direction cache. Tests compare the fast path against it.
  [[nodiscard]] LinearImages render_linear_reference(const CameraModel& model,
                                                     const Pose& T_world_camera,
                                                     const std::optional<Pose>& T_world_projector,
                                                     const ProjectorParams& projector) const;

  /// Closest hit along a ray (direction need not be unit); nullopt for a miss.
  [[nodiscard]] std::optional<RayHit> intersect(const Vec3& origin, const Vec3& direction,
                                                double max_distance = 1e30) const;

  /// Rays per Embree packet on this machine (16 with native AVX-512 support, else 8).
  [[nodiscard]] int packet_width() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Seed of the textured image's sensor noise, given the camera's noise seed.
[[nodiscard]] std::uint64_t textured_noise_seed(std::uint64_t noise_seed);

}  // namespace evg::sim

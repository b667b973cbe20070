#pragma once
// Ray-traced rendering of a World with Embree (kept out of this header).
#include <cstdint>
#include <memory>
#include <optional>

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
  ImageU8 textured;  ///< lit with the projector (for matching); empty if not asked
  ImageU8 plain;     ///< regular light only (for colouring and learning)
  ImageF depth;      ///< z-depth along the optical axis [m]; 0 where nothing was hit
  ImageU8 material;  ///< material id per pixel, 255 where nothing was hit
};

struct RayHit {
  double distance = 0;  ///< along the unit ray [m]
  Vec3 normal{0, 0, 1};
  int mesh = -1;
  int triangle = -1;
};

class Renderer {
 public:
  explicit Renderer(const World& world);  ///< builds the BVH; the world must outlive this
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders one camera. `T_world_projector` is the projector's pose for the textured image
  /// (nullopt: no textured image). Deterministic for the same inputs.
  RenderedImages render(const RenderCamera& camera, const std::optional<Pose>& T_world_projector,
                        const ProjectorParams& projector) const;

  /// Closest hit along a ray (direction need not be unit); nullopt for a miss.
  std::optional<RayHit> intersect(const Vec3& origin, const Vec3& direction,
                                  double max_distance = 1e30) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace evg::sim

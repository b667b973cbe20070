#pragma once
// Private pieces of the renderer: the Embree scene (RAII) and the shading model shared by the
// packet path and the single-ray reference path.
#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "evg/core/pose.hpp"
#include "evg/sim/projector.hpp"
#include "evg/sim/render.hpp"
#include "evg/sim/world.hpp"

namespace evg::sim::render_detail {

using Vec3f = Eigen::Vector3f;

/// One Embree device and one committed scene with a triangle geometry per mesh (geometry id =
/// mesh index). Embree errors go to a callback that records the first; check() throws it.
class EmbreeScene {
 public:
  explicit EmbreeScene(const World& world);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  [[nodiscard]] RTCScene scene() const { return scene_; }
  [[nodiscard]] int packet_width() const { return packet_width_; }
  /// Throws evg::Error if Embree reported an error since construction.
  void check(const std::string& during) const;

 private:
  static void on_error(void* self, RTCError code, const char* message);
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  int packet_width_ = 8;
  mutable std::mutex mutex_;
  std::string first_error_;
};

/// A primary hit turned into what shading needs.
struct SurfacePoint {
  Vec3f p_world;
  Vec3f normal;  ///< unit, facing the viewer
  Vec3f albedo;
  float depth = 0;  ///< z-depth [m]
  std::uint8_t material = 255;
  std::uint16_t instance = 0;  ///< object index + 1, 0 = none
};

/// Light arriving from one emitter if nothing blocks it.
struct Emission {
  bool active = false;
  Vec3f direction;     ///< unit, from the surface towards the emitter
  float distance = 0;  ///< [m]
  Vec3f irradiance;    ///< colour * intensity * cos / r^2 (times the projector pattern)
};

/// Shading model of one render: the world's lights (emitters 0..L-1) plus, when asked, the
/// projector (emitter L).
class Shader {
 public:
  Shader(const World& world, const RenderSettings& settings, const ProjectorPattern* pattern,
         const std::optional<Pose>& T_world_projector, double projector_intensity);

  /// `ray_dx`, `ray_dy`: world directions of the next pixel right and below (ray differentials
  /// for the texture footprint); `dir_z_camera`: the ray's optical-axis component.
  [[nodiscard]] SurfacePoint surface(const Vec3f& origin, const Vec3f& dir, float t,
                                     const Vec3f& Ng, unsigned geom, unsigned prim, float u,
                                     float v, const Vec3f& ray_dx, const Vec3f& ray_dy,
                                     float dir_z_camera) const;

  [[nodiscard]] int emitter_count() const { return int(world_.lights.size()) + (pattern_ ? 1 : 0); }
  [[nodiscard]] bool is_projector(int emitter) const {
    return emitter == int(world_.lights.size());
  }
  [[nodiscard]] Emission emission(const SurfacePoint& s, int emitter) const;
  /// Origin of a shadow ray, pushed off the surface so it does not hit its own triangle.
  [[nodiscard]] static Vec3f shadow_origin(const SurfacePoint& s);
  [[nodiscard]] float ambient() const { return ambient_; }
  [[nodiscard]] const Vec3f& background() const { return background_; }

 private:
  [[nodiscard]] Vec3f albedo(const Material& m, const Vec3f& p, const Vec3f& n,
                             const Eigen::Vector2f& uv, const Vec3f& dpdx, const Vec3f& dpdy) const;
  struct PointLight {
    Vec3f position, radiant;  ///< radiant = colour * intensity
  };
  const World& world_;
  std::vector<PointLight> lights_;  ///< World::lights in float, converted once per render
  RenderSettings settings_;
  const ProjectorPattern* pattern_;
  Eigen::Matrix3f R_projector_world_;
  Vec3f projector_position_;
  float projector_intensity_ = 0;
  float ambient_ = 0;
  Vec3f background_;
};

/// Shadow-ray end short of the emitter, and the push off the surface [m].
inline constexpr float kShadowOffset = 2e-4f;

/// A camera's pose for one render, in float.
struct Frame {
  Eigen::Matrix3f R_world_camera;
  Vec3f origin;
  int width = 0, height = 0;
};

using DirectionTable = std::vector<Vec3f>;  ///< unit rays in the optical frame, row-major

inline constexpr int kTilePx = 16;  ///< 256 pixels a task: enough work, small enough to balance

/// What the tracing of one render's tiles shares.
struct TileContext {
  RTCScene scene;
  const Shader& shader;
  const Frame& frame;
  const DirectionTable& directions;
  LinearImages& out;
};

/// Traces the kTilePx x kTilePx tile at (tx, ty) in packets of `packet_width` (8 or 16) rays.
void trace_tile(const TileContext& context, int packet_width, int tx, int ty);

/// One pixel with single rays (rtcIntersect1, rtcOccluded1) and no caches: the plain algorithm
/// the packet path must reproduce.
void trace_reference_pixel(RTCScene scene, const Shader& shader, const Frame& frame,
                           const CameraModel& model, int x, int y, LinearImages& out);

/// A single ray from `origin` along unit `dir`, from 0 to `tfar`.
void set_ray(RTCRay& ray, const Vec3f& origin, const Vec3f& dir, float tfar);

}  // namespace evg::sim::render_detail

// The robot's cylinder placed along a path of stops and tested against the fixed world.
#include "evg/physics/robot_path.hpp"

#include <cmath>

#include "bullet_shapes.hpp"
#include "evg/core/error.hpp"

namespace evg::physics {
namespace {

/// Reaching in by less than this is touching, not a collision [m].
constexpr double kTouch_m = 1e-4;
/// The robot cylinder's edges are rounded by this (inside its radius and height) [m].
constexpr double kRobotMargin_m = 0.002;

struct Contact {
  int object = -1;  ///< user index: the input's mesh index
  Vec3 point{0, 0, 0};
  double depth = 0.0;
};

/// Keeps the deepest contact with the world (ties: the lowest mesh index).
struct DeepestContact : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* probe = nullptr;
  std::optional<Contact> deepest;

  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    const bool world_is_b = a->getCollisionObject() == probe;
    const btCollisionObject* other = world_is_b ? b->getCollisionObject() : a->getCollisionObject();
    const Contact c{
        other->getUserIndex(),
        detail::from_bt(world_is_b ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA()),
        -double(cp.getDistance())};
    if (c.depth > kTouch_m && (!deepest || c.depth > deepest->depth ||
                               (c.depth == deepest->depth && c.object < deepest->object)))
      deepest = c;
    return 0;
  }
};

class RobotProbe {
 public:
  RobotProbe(const std::vector<StaticMesh>& world, const RobotBody& robot)
      : shapes_(detail::make_static_shapes(world)),
        half_height_((robot.height_m - robot.clearance_m) / 2),
        lift_(robot.clearance_m + half_height_),
        cylinder_(btVector3(robot.radius_m, robot.radius_m, half_height_)) {
    cylinder_.setMargin(std::min(kRobotMargin_m, 0.1 * std::min(robot.radius_m, half_height_)));
    probe_.setCollisionShape(&cylinder_);
    for (const detail::StaticShape& s : shapes_) {
      objects_.push_back(std::make_unique<btCollisionObject>());
      objects_.back()->setCollisionShape(s.shape.get());
      objects_.back()->setUserIndex(s.mesh);
      world_.addCollisionObject(objects_.back().get());
    }
  }
  ~RobotProbe() {
    for (auto& o : objects_) world_.removeCollisionObject(o.get());
  }
  RobotProbe(const RobotProbe&) = delete;
  RobotProbe& operator=(const RobotProbe&) = delete;

  /// The deepest contact of the robot standing at `base` (x, y, floor z), if any.
  std::optional<Contact> at(const Vec3& base) {
    probe_.setWorldTransform(
        btTransform(btMatrix3x3::getIdentity(), detail::to_bt(base + Vec3(0, 0, lift_))));
    DeepestContact callback;
    callback.probe = &probe_;
    world_.contactTest(&probe_, callback);
    return callback.deepest;
  }

 private:
  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_{&configuration_};
  btDbvtBroadphase broadphase_;
  btCollisionWorld world_{&dispatcher_, &broadphase_, &configuration_};
  std::vector<detail::StaticShape> shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  double half_height_, lift_;
  btCylinderShapeZ cylinder_;
  btCollisionObject probe_;
};

void require(bool ok, const char* key, const std::string& message) {
  if (!ok) throw InputError("robot", 0, key, message);
}

}  // namespace

void RobotBody::validate() const {
  require(std::isfinite(radius_m) && radius_m > 0.0, "radius_m", "must be positive");
  require(std::isfinite(clearance_m) && clearance_m >= 0.0, "clearance_m",
          "must be zero or positive");
  require(std::isfinite(height_m) && height_m > clearance_m, "height_m",
          "must be above the clearance");
}

std::optional<PathHit> first_path_collision(const std::vector<StaticMesh>& world,
                                            const RobotBody& robot, const std::vector<Vec3>& stops,
                                            double step_m) {
  robot.validate();
  if (!(std::isfinite(step_m) && step_m > 0.0))
    throw InputError("robot path", 0, "step_m", "must be positive");
  for (std::size_t i = 0; i < stops.size(); ++i)
    if (!stops[i].allFinite())
      throw InputError("robot path", 0, "stops[" + std::to_string(i) + "]", "must be finite");
  RobotProbe probe(world, robot);
  const auto hit = [&](int stop, int to_stop, const Contact& c) {
    return PathHit{stop, to_stop, world[std::size_t(c.object)].name, c.point, c.depth};
  };
  for (std::size_t s = 0; s < stops.size(); ++s) {
    if (auto c = probe.at(stops[s])) return hit(int(s), -1, *c);
    if (s + 1 == stops.size()) break;
    // The sweep to the next stop, sampled strictly between the two stops.
    const Vec3 a = stops[s], b = stops[s + 1];
    const int samples = int(std::ceil((b - a).norm() / step_m));
    for (int k = 1; k < samples; ++k)
      if (auto c = probe.at(a + (b - a) * (double(k) / samples)))
        return hit(int(s), int(s) + 1, *c);
  }
  return std::nullopt;
}

}  // namespace evg::physics

// Bodies dropped onto fixed geometry in a single-threaded Bullet world with a fixed step.
#include "evg/physics/settle.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "bullet_shapes.hpp"
#include "evg/core/error.hpp"

namespace evg::physics {
namespace {

/// Solver passes per step: with 20, a box 0.4 m tall dropped flat from 0.5 m skids 2 cm as it
/// lands; 50 keep it within 6 mm.
constexpr int kSolverIterations = 50;
/// A convex pair touching at a single point is perturbed (kPerturbations times) to find more
/// contact points in the same step: a face landing on the floor then touches it along its
/// whole extent at once instead of at one corner, so a box dropped flat lands flat rather than
/// rocking and skidding off by up to 20 cm. Perturbing pairs that already have two points (or
/// more) sets resting bodies trembling, and polyhedral contact clipping does the same as this
/// at ten times the cost.
constexpr int kPerturbations = 3;
constexpr int kPerturbBelowPoints = 2;

void require(bool ok, const char* key, const std::string& message) {
  if (!ok) throw InputError("settle", 0, key, message);
}

/// A Bullet world with the objects it owns; destroyed in reverse order of creation.
struct DynamicsWorld {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  std::vector<detail::StaticShape> static_shapes;
  std::vector<detail::BodyShape> body_shapes;
  std::vector<std::unique_ptr<btRigidBody>> statics, bodies;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;

  DynamicsWorld() {
    configuration.setConvexConvexMultipointIterations(kPerturbations, kPerturbBelowPoints);
  }
  ~DynamicsWorld() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
    for (auto& s : statics) world.removeRigidBody(s.get());
  }
};

void add_statics(DynamicsWorld& w, const std::vector<StaticMesh>& meshes, const SettleParams& p) {
  w.static_shapes = detail::make_static_shapes(meshes);
  for (detail::StaticShape& s : w.static_shapes) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, s.shape.get());
    info.m_friction = p.friction;
    info.m_restitution = p.restitution;
    w.statics.push_back(std::make_unique<btRigidBody>(info));
    w.world.addRigidBody(w.statics.back().get());
  }
}

/// Whether a body has a part that can roll or spin on a point contact (a cylinder or a hull).
/// Only those get rolling friction: flat faces need none, and Bullet's rolling constraints set
/// a body standing on several contacts (a chair on four legs) jittering.
bool rounded(const Body& body) {
  for (const ConvexPart& p : body.parts)
    if (p.kind != ConvexPart::Kind::kBox) return true;
  return false;
}

void add_bodies(DynamicsWorld& w, const std::vector<Body>& bodies, const SettleParams& p) {
  for (const Body& body : bodies) w.body_shapes.push_back(detail::make_body_shape(body));
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    detail::BodyShape& s = w.body_shapes[i];
    w.motion_states.push_back(std::make_unique<btDefaultMotionState>(
        detail::to_bt(bodies[i].T_world_body) * s.T_body_com));
    btRigidBody::btRigidBodyConstructionInfo info(bodies[i].mass_kg, w.motion_states.back().get(),
                                                  s.shape(), s.inertia);
    info.m_friction = p.friction;
    info.m_restitution = p.restitution;
    if (rounded(bodies[i])) info.m_rollingFriction = info.m_spinningFriction = p.rolling_friction_m;
    auto rigid = std::make_unique<btRigidBody>(info);
    rigid->setActivationState(DISABLE_DEACTIVATION);
    // Continuous collision, so that a fast small body cannot pass through a thin surface
    // (Bullet sweeps bodies of one convex part only; compounds are not swept).
    rigid->setCcdMotionThreshold(0.5 * s.min_size_m);
    rigid->setCcdSweptSphereRadius(0.4 * s.min_size_m);
    w.world.addRigidBody(rigid.get());
    w.bodies.push_back(std::move(rigid));
  }
}

/// Deepest contact Bullet finds between the settled bodies and anything else [m].
double max_penetration(btDiscreteDynamicsWorld& world) {
  world.performDiscreteCollisionDetection();
  double deepest = 0.0;
  btDispatcher* dispatcher = world.getDispatcher();
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    for (int c = 0; c < manifold->getNumContacts(); ++c)
      deepest = std::max(deepest, -double(manifold->getContactPoint(c).getDistance()));
  }
  return deepest;
}

}  // namespace

void SettleParams::validate() const {
  require(std::isfinite(time_step_s) && time_step_s > 0.0 && time_step_s <= 0.1, "time_step_s",
          "must be in (0, 0.1] s");
  require(max_steps >= 1, "max_steps", "must be at least 1");
  require(std::isfinite(rest_linear_m_s) && rest_linear_m_s > 0.0, "rest_linear_m_s",
          "must be positive");
  require(std::isfinite(rest_angular_rad_s) && rest_angular_rad_s > 0.0, "rest_angular_rad_s",
          "must be positive");
  require(std::isfinite(friction) && friction >= 0.0, "friction", "must be zero or positive");
  require(restitution >= 0.0 && restitution <= 1.0, "restitution", "must be in [0, 1]");
  require(std::isfinite(rolling_friction_m) && rolling_friction_m >= 0.0, "rolling_friction_m",
          "must be zero or positive");
  require(std::isfinite(rest_time_s) && rest_time_s >= 0.0, "rest_time_s",
          "must be zero or positive");
  require(std::isfinite(gravity_m_s2) && gravity_m_s2 >= 0.0, "gravity_m_s2",
          "must be zero or positive");
}

SettleResult settle(const std::vector<StaticMesh>& statics, const std::vector<Body>& bodies,
                    const SettleParams& params) {
  params.validate();
  DynamicsWorld w;
  w.world.setGravity(btVector3(0, 0, -params.gravity_m_s2));
  w.world.getSolverInfo().m_numIterations = kSolverIterations;
  // Bullet ignores a swept hit unless the step moves the body more than this into the surface
  // (default 4 cm, more than a small body moves in a step): 1 mm.
  w.world.getDispatchInfo().m_allowedCcdPenetration = 0.001;
  add_statics(w, statics, params);
  add_bodies(w, bodies, params);

  SettleResult result;
  // Rest is judged over windows of rest_time_s: every body stayed within rest_linear_m_s x
  // window of where its centre of mass was when the window began, and turned less than
  // rest_angular_rad_s x window, at every step of it. Bullet leaves bodies on contacts
  // trembling at some mm/s from step to step; what matters is that they no longer go anywhere.
  const int window = std::max(1, int(std::ceil(params.rest_time_s / params.time_step_s)));
  const double window_s = window * params.time_step_s;
  std::vector<btTransform> start(w.bodies.size());
  std::vector<double> moved(w.bodies.size()), turned(w.bodies.size());
  const auto begin_window = [&] {
    for (std::size_t i = 0; i < w.bodies.size(); ++i) {
      start[i] = w.bodies[i]->getCenterOfMassTransform();
      moved[i] = turned[i] = 0.0;
    }
  };
  begin_window();
  result.at_rest = bodies.empty();
  while (result.steps < params.max_steps && !result.at_rest) {
    // maxSubSteps 0: exactly one step of time_step_s, no interpolation, no clock.
    w.world.stepSimulation(params.time_step_s, 0, params.time_step_s);
    ++result.steps;
    for (std::size_t i = 0; i < w.bodies.size(); ++i) {
      const btTransform& T = w.bodies[i]->getCenterOfMassTransform();
      moved[i] = std::max(moved[i], double((T.getOrigin() - start[i].getOrigin()).length()));
      turned[i] = std::max(turned[i],
                           double((start[i].getRotation().inverse() * T.getRotation()).getAngle()));
    }
    if (result.steps % window != 0) continue;
    result.max_linear_m_s = *std::max_element(moved.begin(), moved.end()) / window_s;
    result.max_angular_rad_s = *std::max_element(turned.begin(), turned.end()) / window_s;
    result.at_rest = result.max_linear_m_s < params.rest_linear_m_s &&
                     result.max_angular_rad_s < params.rest_angular_rad_s;
    begin_window();
  }
  result.max_penetration_m = max_penetration(w.world);
  for (std::size_t i = 0; i < bodies.size(); ++i)
    result.T_world_body.push_back(detail::from_bt(w.bodies[i]->getCenterOfMassTransform() *
                                                  w.body_shapes[i].T_body_com.inverse()));
  return result;
}

}  // namespace evg::physics

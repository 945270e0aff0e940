#include "opapack/sim/bullet_simulator.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "opapack/core/error.hpp"
#include "opapack/core/named.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/geometry/hull.hpp"
#include "opapack/geometry/mass.hpp"
#include "opapack/geometry/raster.hpp"
#include "opapack/packing/metrics.hpp"
#include "opapack/packing/scene.hpp"

namespace opapack::sim {
namespace {

constexpr double kGravity = 9.81;

btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

btTransform to_bt(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  return btTransform(basis, to_bt(t.translation()));
}

Eigen::Isometry3d from_bt(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = b[i][j];
  }
  out.translation() = Eigen::Vector3d(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z());
  return out;
}

bool resting(const btRigidBody& body, const BulletConfig& config) {
  return body.getLinearVelocity().length() < config.rest_linear_m_s && body.getAngularVelocity().length() < config.rest_angular_rad_s;
}

void check_positive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0) throw_usage(std::string("physics ") + field + " " + std::to_string(value) + " must be positive");
}

}  // namespace

void BulletConfig::validate() const {
  check_positive("time step", time_step_s);
  check_positive("rest speed", rest_linear_m_s);
  check_positive("rest angular speed", rest_angular_rad_s);
  check_positive("margin", margin_m);
  check_positive("moved threshold", moved_threshold_m);
  check_positive("sleep time", sleep_after_s);
  check_positive("wake speed", wake_speed_m_s);
  if (!(touch_m >= 0) || !std::isfinite(touch_m)) throw_usage("physics touch distance " + std::to_string(touch_m) + " m must be >= 0");
  if (!(friction >= 0) || !std::isfinite(friction)) throw_usage("physics friction " + std::to_string(friction) + " must be >= 0");
  if (!(restitution >= 0) || restitution > 1) throw_usage("physics restitution " + std::to_string(restitution) + " must be in 0..1");
  if (!(release_height_m >= 0)) throw_usage("physics release height " + std::to_string(release_height_m) + " m must be >= 0");
  if (rest_steps < 1 || max_steps < 1) throw_usage("physics rest steps and step limit must be at least 1");
  if (max_parts < 1) throw_usage("physics max parts " + std::to_string(max_parts) + " must be at least 1");
  if (!(mass_scale_min > 0) || !(mass_scale_max >= mass_scale_min) || !std::isfinite(mass_scale_max)) {
    throw_usage("physics mass scale range " + std::to_string(mass_scale_min) + ".." + std::to_string(mass_scale_max) +
                " must be positive with min <= max");
  }
}

std::vector<geometry::TriangleMesh> simulation_parts(const std::vector<geometry::TriangleMesh>& parts, int max_parts) {
  if (max_parts < 1) throw_usage("physics max parts " + std::to_string(max_parts) + " must be at least 1");
  if (parts.size() <= static_cast<std::size_t>(max_parts)) return parts;
  std::vector<geometry::TriangleMesh> meshes = parts;
  std::vector<double> volumes;
  for (const auto& part : parts) volumes.push_back(geometry::surface_mass_properties(part).volume_m3);
  const auto joint = [&](std::size_t i, std::size_t j) {
    std::vector<Eigen::Vector3d> all = meshes[i].vertices;
    all.insert(all.end(), meshes[j].vertices.begin(), meshes[j].vertices.end());
    return geometry::convex_hull(all, "simulation parts");
  };
  const auto added = [&](std::size_t i, std::size_t j) { return joint(i, j).volume_m3() - volumes[i] - volumes[j]; };
  // cost[i][j], i < j: the volume merging i and j adds; recomputed only for the merged part.
  const std::size_t n = parts.size();
  std::vector<std::vector<double>> cost(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) cost[i][j] = added(i, j);
  }
  std::vector<bool> alive(n, true);
  for (std::size_t remaining = n; remaining > static_cast<std::size_t>(max_parts); --remaining) {
    std::size_t best_i = 0, best_j = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; alive[i] && j < n; ++j) {
        if (alive[j] && cost[i][j] < best) {
          best = cost[i][j];
          best_i = i;
          best_j = j;
        }
      }
    }
    const geometry::ConvexHull merged = joint(best_i, best_j);
    meshes[best_i] = merged.mesh;
    volumes[best_i] = merged.volume_m3();
    alive[best_j] = false;
    for (std::size_t k = 0; k < n; ++k) {
      if (!alive[k] || k == best_i) continue;
      cost[std::min(k, best_i)][std::max(k, best_i)] = added(std::min(k, best_i), std::max(k, best_i));
    }
  }
  std::vector<geometry::TriangleMesh> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (alive[i]) out.push_back(std::move(meshes[i]));
  }
  return out;
}

bool PhysicsRandomization::varies() const {
  return friction_min < friction_max || restitution_min < restitution_max || mass_scale_min < mass_scale_max;
}

void PhysicsRandomization::validate() const {
  const auto range = [](const char* name, double lo, double hi, double lowest, double highest) {
    if (!(lo >= lowest) || !(hi <= highest) || !(lo <= hi)) {
      throw_usage(std::string("physics randomisation: ") + name + " range " + std::to_string(lo) + ".." + std::to_string(hi) +
                  " must lie in " + std::to_string(lowest) + ".." + std::to_string(highest) + " with min <= max");
    }
  };
  range("friction", friction_min, friction_max, 0.0, 10.0);
  range("restitution", restitution_min, restitution_max, 0.0, 1.0);
  range("mass scale", mass_scale_min, mass_scale_max, 0.01, 100.0);
}

BulletConfig randomized(const BulletConfig& base, const PhysicsRandomization& ranges, std::uint64_t seed) {
  ranges.validate();
  Rng rng(seed);
  BulletConfig c = base;
  c.friction = rng.uniform(ranges.friction_min, ranges.friction_max);
  c.restitution = rng.uniform(ranges.restitution_min, ranges.restitution_max);
  c.mass_scale_min = ranges.mass_scale_min;
  c.mass_scale_max = ranges.mass_scale_max;
  c.mass_seed = rng.next_u64();
  return c;
}

struct BulletSimulator::Body {
  std::vector<std::unique_ptr<btConvexHullShape>> parts;
  std::unique_ptr<btCompoundShape> compound;
  std::unique_ptr<btDefaultMotionState> motion;
  std::unique_ptr<btRigidBody> body;
  Eigen::Isometry3d principal = Eigen::Isometry3d::Identity();  ///< object frame -> body frame
  Eigen::Vector3d planned_origin = Eigen::Vector3d::Zero();    ///< body origin (centre of mass) as planned
  std::size_t object = 0;
  btScalar mass = 0;
  btVector3 inertia{0, 0, 0};
  bool fallen = false;
  bool moved = false;
  bool frozen = false;  ///< static until a moving object touches it (BulletConfig::freeze_at_rest)
  int calm_steps = 0;   ///< consecutive steps at rest while dynamic
  /// The settled parts on the container grid; null while the planned maps describe it.
  std::shared_ptr<const geometry::GridMaps> maps;
  btTransform mapped_at;    ///< the pose `maps` were made at
};

// Bullet's world with its own sleep time instead of the process-wide gDeactivationTime: the same
// activation update as btDiscreteDynamicsWorld's (Bullet 3.24), with btRigidBody::wantsSleeping
// reading `sleep_after_s`.
class DynamicsWorld final : public btDiscreteDynamicsWorld {
 public:
  DynamicsWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase, btConstraintSolver* solver,
                btCollisionConfiguration* configuration, btScalar sleep_after_s)
      : btDiscreteDynamicsWorld(dispatcher, broadphase, solver, configuration), sleep_after_s_(sleep_after_s) {}

 protected:
  void updateActivationState(btScalar time_step) override {
    for (int i = 0; i < m_nonStaticRigidBodies.size(); i++) {
      btRigidBody* body = m_nonStaticRigidBodies[i];
      if (body == nullptr) continue;
      body->updateDeactivation(time_step);
      if (wants_sleeping(*body)) {
        if (body->isStaticOrKinematicObject()) {
          body->setActivationState(ISLAND_SLEEPING);
        } else {
          if (body->getActivationState() == ACTIVE_TAG) body->setActivationState(WANTS_DEACTIVATION);
          if (body->getActivationState() == ISLAND_SLEEPING) {
            body->setAngularVelocity(btVector3(0, 0, 0));
            body->setLinearVelocity(btVector3(0, 0, 0));
          }
        }
      } else if (body->getActivationState() != DISABLE_DEACTIVATION) {
        body->setActivationState(ACTIVE_TAG);
      }
    }
  }

 private:
  bool wants_sleeping(const btRigidBody& body) const {
    const int state = body.getActivationState();
    if (state == DISABLE_DEACTIVATION || gDisableDeactivation) return false;
    if (state == ISLAND_SLEEPING || state == WANTS_DEACTIVATION) return true;
    return body.getDeactivationTime() > sleep_after_s_;
  }
  btScalar sleep_after_s_;
};

struct BulletSimulator::World {
  explicit World(btScalar sleep_after_s) : dynamics(&dispatcher, &broadphase, &solver, &configuration, sleep_after_s) {
    dynamics.setGravity(btVector3(0, 0, -kGravity));
    // Static objects never move: only simulated objects need their bounds recomputed each step.
    dynamics.setForceUpdateAllAabbs(false);
    // Deep, heavily loaded stacks jitter with the default 10 solver iterations.
    dynamics.getSolverInfo().m_numIterations = 30;
  }
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  DynamicsWorld dynamics;
  std::vector<std::unique_ptr<btBoxShape>> static_shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> static_states;
  std::vector<std::unique_ptr<btRigidBody>> static_bodies;
  std::vector<std::unique_ptr<Body>> bodies;
  int last_steps = 0;
  std::vector<Body*> to_wake;  ///< scratch of wake_touched(), kept to allocate once
  Rng mass_rng{0};              ///< draws the mass scales (BulletConfig::mass_scale_min/max)

  ~World() {
    for (auto& b : bodies) dynamics.removeRigidBody(b->body.get());
    for (auto& s : static_bodies) dynamics.removeRigidBody(s.get());
  }

  // Switching a body between static and dynamic goes through removal and re-insertion: Bullet
  // files a body as static or dynamic (broadphase group, island bookkeeping) when it is added.
  void freeze(Body& b) {
    dynamics.removeRigidBody(b.body.get());
    b.body->setCollisionFlags(b.body->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    b.body->setMassProps(0, btVector3(0, 0, 0));
    b.body->updateInertiaTensor();
    b.body->setLinearVelocity(btVector3(0, 0, 0));
    b.body->setAngularVelocity(btVector3(0, 0, 0));
    dynamics.addRigidBody(b.body.get());
    b.frozen = true;
  }
  void unfreeze(Body& b) {
    dynamics.removeRigidBody(b.body.get());
    b.body->setCollisionFlags(b.body->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT);
    b.body->setMassProps(b.mass, b.inertia);
    b.body->updateInertiaTensor();
    dynamics.addRigidBody(b.body.get());
    b.body->activate(true);
    b.frozen = false;
    b.calm_steps = 0;
  }

  /// Wakes every frozen body that a moving dynamic body touches: faster than `speed_m_s` at a
  /// contact point no farther apart than `touch_m`.
  void wake_touched(double speed_m_s, double touch_m) {
    to_wake.clear();
    const int manifolds = dispatcher.getNumManifolds();
    for (int k = 0; k < manifolds; ++k) {
      const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(k);
      const int a = manifold->getBody0()->getUserIndex(), c = manifold->getBody1()->getUserIndex();
      if (a < 0 || c < 0) continue;
      Body* first = bodies[static_cast<std::size_t>(a)].get();
      Body* second = bodies[static_cast<std::size_t>(c)].get();
      if (first->frozen == second->frozen) continue;
      Body* frozen = first->frozen ? first : second;
      const btRigidBody* moving = (first->frozen ? second : first)->body.get();
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        const btManifoldPoint& point = manifold->getContactPoint(p);
        if (point.getDistance() > touch_m) continue;
        const btVector3& at = first->frozen ? point.getPositionWorldOnB() : point.getPositionWorldOnA();
        if (moving->getVelocityInLocalPoint(at - moving->getCenterOfMassPosition()).length() > speed_m_s) {
          to_wake.push_back(frozen);
          break;
        }
      }
    }
    // In body order, whatever order the manifolds came in, so stepping stays deterministic.
    std::sort(to_wake.begin(), to_wake.end(), [](const Body* x, const Body* y) { return x->body->getUserIndex() < y->body->getUserIndex(); });
    to_wake.erase(std::unique(to_wake.begin(), to_wake.end()), to_wake.end());
    for (Body* b : to_wake) unfreeze(*b);
  }

  void add_static_box(const Eigen::Vector3d& half, const Eigen::Vector3d& centre, const BulletConfig& config) {
    auto shape = std::make_unique<btBoxShape>(to_bt(half));
    shape->setMargin(config.margin_m);
    auto state = std::make_unique<btDefaultMotionState>(btTransform(btQuaternion::getIdentity(), to_bt(centre)));
    btRigidBody::btRigidBodyConstructionInfo info(0, state.get(), shape.get());
    info.m_friction = config.friction;
    info.m_restitution = config.restitution;
    auto body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(-1);
    dynamics.addRigidBody(body.get());
    static_shapes.push_back(std::move(shape));
    static_states.push_back(std::move(state));
    static_bodies.push_back(std::move(body));
  }
};

BulletSimulator::BulletSimulator(BulletConfig config) : config_(config) { config_.validate(); }
BulletSimulator::~BulletSimulator() = default;

int BulletSimulator::last_settle_steps() const { return world_ ? world_->last_steps : 0; }

double BulletSimulator::body_mass_kg(std::size_t i) const {
  if (!world_ || i >= world_->bodies.size()) throw_internal("BulletSimulator::body_mass_kg: no body " + std::to_string(i));
  return world_->bodies[i]->mass;
}

void BulletSimulator::step() {
  if (world_) world_->dynamics.stepSimulation(config_.time_step_s, 0, config_.time_step_s);
}

void BulletSimulator::wake_all() {
  if (!world_) return;
  for (auto& b : world_->bodies) {
    if (b->frozen) world_->unfreeze(*b);
    b->body->activate(true);
  }
}

void BulletSimulator::reset(const packing::PackingModel& model, const packing::PackingState&) {
  // A fresh world per episode: Bullet's caches and warm starts would otherwise carry over and
  // break determinism.
  world_ = std::make_unique<World>(btScalar(config_.sleep_after_s));
  // The parts cache is keyed by catalog index, valid only for the catalog it was filled from.
  if (parts_catalog_ != &model.catalog()) {
    parts_.clear();
    parts_catalog_ = &model.catalog();
  }
  world_->mass_rng = Rng(config_.mass_seed);
  const auto& c = model.config();
  const double t = 0.05;  // wall thickness
  // A floor much larger than the container, so objects that fall out come to rest outside.
  world_->add_static_box({1.0, 1.0, t}, {c.width_m / 2, c.length_m / 2, -t}, config_);
  world_->add_static_box({t, c.length_m / 2 + t, c.height_m / 2}, {-t, c.length_m / 2, c.height_m / 2}, config_);
  world_->add_static_box({t, c.length_m / 2 + t, c.height_m / 2}, {c.width_m + t, c.length_m / 2, c.height_m / 2}, config_);
  world_->add_static_box({c.width_m / 2, t, c.height_m / 2}, {c.width_m / 2, -t, c.height_m / 2}, config_);
  world_->add_static_box({c.width_m / 2, t, c.height_m / 2}, {c.width_m / 2, c.length_m + t, c.height_m / 2}, config_);
}

BulletSimulator::Body& BulletSimulator::add_body(const packing::PackingModel& model, const packing::Placement& placement,
                                                 const Eigen::Isometry3d& object_pose) {
  const auto& object = *model.object(placement.object).object;
  auto body = std::make_unique<Body>();
  body->object = placement.object;
  auto cached = parts_.find(placement.object);
  if (cached == parts_.end()) cached = parts_.emplace(placement.object, simulation_parts(object.convex_parts, config_.max_parts)).first;
  const std::vector<geometry::TriangleMesh>& convex_parts = cached->second;

  // The compound of the convex parts, re-centred on its principal axes.
  auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(convex_parts.size()));
  std::vector<btScalar> masses;
  std::vector<geometry::MassProperties> part_masses;
  double total_volume = 0;
  for (const auto& part : convex_parts) {
    part_masses.push_back(geometry::surface_mass_properties(part));
    total_volume += part_masses.back().volume_m3;
  }
  // Level 0 still has some mass. The scale is drawn only when it varies, so the default draws nothing.
  const double scale = config_.mass_scale_min < config_.mass_scale_max
                           ? world_->mass_rng.uniform(config_.mass_scale_min, config_.mass_scale_max)
                           : config_.mass_scale_min;
  const double mass = std::max(model.object(placement.object).weight_kg, 1e-3) * scale;
  // Each part is centred on its own centre of mass: Bullet combines the parts' masses at their
  // child origins, so the compound's centre of mass and inertia come out right.
  for (std::size_t k = 0; k < convex_parts.size(); ++k) {
    const auto& part = convex_parts[k];
    const auto& part_mass = part_masses[k];
    auto hull = std::make_unique<btConvexHullShape>();
    for (const auto& v : part.vertices) hull->addPoint(to_bt(Eigen::Vector3d(v - part_mass.center_of_mass_m)), false);
    hull->recalcLocalAabb();
    hull->setMargin(config_.margin_m);
    compound->addChildShape(btTransform(btQuaternion::getIdentity(), to_bt(part_mass.center_of_mass_m)), hull.get());
    masses.push_back(mass * part_mass.volume_m3 / total_volume);
    body->parts.push_back(std::move(hull));
  }
  btTransform principal;
  btVector3 inertia;
  compound->calculatePrincipalAxisTransform(masses.data(), principal, inertia);
  for (int k = 0; k < compound->getNumChildShapes(); ++k) {
    compound->updateChildTransform(k, principal.inverse() * compound->getChildTransform(k), k + 1 == compound->getNumChildShapes());
  }
  compound->setMargin(config_.margin_m);
  body->principal = from_bt(principal);

  body->planned_origin = (packing::placement_pose(model, placement) * body->principal).translation();
  body->motion = std::make_unique<btDefaultMotionState>(to_bt(object_pose * body->principal));
  btRigidBody::btRigidBodyConstructionInfo info(mass, body->motion.get(), compound.get(), inertia);
  info.m_friction = config_.friction;
  info.m_restitution = config_.restitution;
  info.m_rollingFriction = config_.rolling_friction;  // so round objects come to rest instead of rolling on
  info.m_spinningFriction = config_.rolling_friction;
  info.m_linearDamping = config_.linear_damping;
  info.m_angularDamping = config_.angular_damping;
  body->body = std::make_unique<btRigidBody>(info);
  body->body->setSleepingThresholds(config_.rest_linear_m_s, config_.rest_angular_rad_s);
  body->body->setUserIndex(static_cast<int>(world_->bodies.size()));
  body->mass = mass;
  body->inertia = inertia;
  body->compound = std::move(compound);
  world_->dynamics.addRigidBody(body->body.get());
  world_->bodies.push_back(std::move(body));
  return *world_->bodies.back();
}

packing::StepOutcome BulletSimulator::place(const packing::PackingModel& model, packing::PackingState& state,
                                            const packing::Placement& placement) {
  Eigen::Isometry3d release = packing::placement_pose(model, placement);
  release.translation().z() += config_.release_height_m;
  return place_released(model, state, placement, release);
}

packing::StepOutcome BulletSimulator::place_released(const packing::PackingModel& model, packing::PackingState& state,
                                                     const packing::Placement& placement, const Eigen::Isometry3d& released_pose) {
  if (!world_) throw_internal("BulletSimulator::place before reset");
  add_body(model, placement, released_pose);
  world_->last_steps = settle();
  state.apply(model, placement);
  return read_back(model, state);
}

bool BulletSimulator::predict(const packing::PackingModel& model, const packing::PackingState& state,
                              const packing::Placement& placement, packing::PackingState& predicted) {
  // A world of its own, put back whatever happens, so the episode's world never sees it.
  struct Restore {
    std::unique_ptr<World>& slot;
    std::unique_ptr<World> saved;
    ~Restore() { slot = std::move(saved); }
  } restore{world_, std::move(world_)};
  reset(model, state);
  for (const auto& p : state.placed()) {
    Body& b = add_body(model, p.placement, p.pose);
    b.fallen = !p.inside;
    b.moved = true;  // counted in the episode already
    b.maps = p.settled_maps;
    b.mapped_at = b.body->getWorldTransform();
    if (config_.freeze_at_rest) world_->freeze(b);  // at rest, as the episode's world left it
  }
  predicted = state;
  place(model, predicted, placement);
  return true;
}



int BulletSimulator::settle() {
  // Step until every dynamic object is at rest for rest_steps consecutive steps, or the limit.
  // In fast mode each object is made static as soon as it has been at rest that long, while the
  // others still move: a quiet neighbour then costs no contact work until something moving
  // touches it again (a rolling scan no longer keeps the whole pile it touched dynamic).
  int calm = 0, steps = 0;
  while (steps < config_.max_steps && calm < config_.rest_steps) {
    world_->dynamics.stepSimulation(config_.time_step_s, 0, config_.time_step_s);
    ++steps;
    if (config_.freeze_at_rest) world_->wake_touched(config_.wake_speed_m_s, config_.touch_m);
    bool at_rest = true;
    for (auto& b : world_->bodies) {
      if (b->frozen) continue;
      const bool still = !b->body->isActive() || resting(*b->body, config_);
      b->calm_steps = still ? b->calm_steps + 1 : 0;
      if (config_.freeze_at_rest && b->calm_steps >= config_.rest_steps) {
        world_->freeze(*b);
        continue;
      }
      if (!b->fallen && b->body->isActive()) at_rest = at_rest && still;
    }
    calm = at_rest ? calm + 1 : 0;
  }
  if (config_.freeze_at_rest) {
    for (auto& b : world_->bodies) {
      if (!b->frozen && (!b->body->isActive() || resting(*b->body, config_))) world_->freeze(*b);
    }
  }
  return steps;
}

packing::StepOutcome BulletSimulator::read_back(const packing::PackingModel& model, packing::PackingState& state) {
  // Read back, count, and rebuild the heightmap from the settled parts.
  packing::StepOutcome outcome;
  const auto& c = model.config();
  auto& placed = state.placed_mutable();
  for (std::size_t i = 0; i < world_->bodies.size(); ++i) {
    auto& b = *world_->bodies[i];
    const btTransform& now = b.body->getWorldTransform();
    const Eigen::Isometry3d body_pose = from_bt(now);
    placed[i].pose = body_pose * b.principal.inverse();
    const Eigen::Vector3d origin = body_pose.translation();
    const bool outside = origin.x() < 0 || origin.y() < 0 || origin.x() > c.width_m || origin.y() > c.length_m || origin.z() < 0;
    if (outside && !b.fallen) {
      b.fallen = true;
      ++outcome.fallen;
    }
    placed[i].inside = !b.fallen;
    if (!b.moved && (origin - b.planned_origin).norm() > config_.moved_threshold_m) {
      b.moved = true;
      ++outcome.moved;
    }
    if (b.fallen) {
      placed[i].settled_maps = b.maps;
      continue;
    }
    // An object that settled within 2 mm and 1 degree of its plan keeps its planned maps:
    // rasterising a pose off by the collision margins would only add slivers at cell borders.
    const Eigen::Isometry3d planned_pose = packing::placement_pose(model, placed[i].placement);
    const double turn = Eigen::AngleAxisd(planned_pose.linear().transpose() * placed[i].pose.linear()).angle();
    if ((placed[i].pose.translation() - planned_pose.translation()).norm() < 2e-3 && turn < M_PI / 180) {
      b.maps.reset();
    } else if (!b.maps || !(now == b.mapped_at)) {
      b.maps = std::make_shared<const geometry::GridMaps>(packing::posed_maps(model, b.object, placed[i].pose));
      b.mapped_at = now;
    }
    placed[i].settled_maps = b.maps;
  }
  state.set_heightmap(packing::scene_heightmap(model, placed));
  return outcome;
}

std::optional<std::vector<double>> BulletSimulator::contact_loads(const packing::PackingModel&, const packing::PackingState& state) {
  if (!world_) return std::nullopt;
  if (state.placed().size() != world_->bodies.size()) throw_internal("BulletSimulator::contact_loads: the state is not this scene's");
  // Frozen objects exchange no impulses: wake every object and let the contact impulses build up
  // over rest_steps steps of the scene at rest. The poses the state records are not changed.
  wake_all();
  for (int k = 0; k < config_.rest_steps; ++k) step();
  std::vector<double> loads(world_->bodies.size(), 0.0);
  // Normal impulses of the last step between two objects: the lower one carries the vertical
  // part of the force the upper one presses on it with. Walls and floor carry no load here.
  const int manifolds = world_->dispatcher.getNumManifolds();
  for (int k = 0; k < manifolds; ++k) {
    const btPersistentManifold* manifold = world_->dispatcher.getManifoldByIndexInternal(k);
    const int a = manifold->getBody0()->getUserIndex(), b = manifold->getBody1()->getUserIndex();
    if (a < 0 || b < 0) continue;
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& point = manifold->getContactPoint(p);
      const double force = point.getAppliedImpulse() / config_.time_step_s;
      const double nz = point.m_normalWorldOnB.z();  // from body 1 towards body 0
      if (nz > 0) loads[static_cast<std::size_t>(b)] += force * nz / kGravity;   // 0 rests on 1
      if (nz < 0) loads[static_cast<std::size_t>(a)] += force * -nz / kGravity;  // 1 rests on 0
    }
  }
  return loads;
}

std::unique_ptr<packing::Simulator> make_simulator(const std::string& physics, const BulletConfig& config) {
  require_one_of(physics, {"none", "bullet"}, "physics mode");
  if (physics == "none") return std::make_unique<packing::NoPhysics>();
  return std::make_unique<BulletSimulator>(config);
}

}  // namespace opapack::sim

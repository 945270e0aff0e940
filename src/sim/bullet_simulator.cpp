#include "opapack/sim/bullet_simulator.hpp"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <mutex>
#include <string>

#include "opapack/core/error.hpp"
#include "opapack/geometry/raster.hpp"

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
  if (!(friction >= 0) || !std::isfinite(friction)) throw_usage("physics friction " + std::to_string(friction) + " must be >= 0");
  if (!(restitution >= 0) || restitution > 1) throw_usage("physics restitution " + std::to_string(restitution) + " must be in 0..1");
  if (!(release_height_m >= 0)) throw_usage("physics release height " + std::to_string(release_height_m) + " m must be >= 0");
  if (rest_steps < 1 || max_steps < 1) throw_usage("physics rest steps and step limit must be at least 1");
}

struct BulletSimulator::World {
  struct Body {
    std::vector<std::unique_ptr<btConvexHullShape>> parts;
    std::unique_ptr<btCompoundShape> compound;
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> body;
    Eigen::Isometry3d principal = Eigen::Isometry3d::Identity();  ///< object frame -> body frame
    Eigen::Vector3d planned_origin = Eigen::Vector3d::Zero();    ///< body origin (centre of mass) as planned
    std::size_t object = 0;
    bool fallen = false;
    bool moved = false;
    geometry::GridMaps maps;  ///< the settled parts on the container grid
    btTransform mapped_at;    ///< the pose the maps were made at
    bool has_maps = false;
  };

  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld dynamics{&dispatcher, &broadphase, &solver, &configuration};
  std::vector<std::unique_ptr<btBoxShape>> static_shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> static_states;
  std::vector<std::unique_ptr<btRigidBody>> static_bodies;
  std::vector<std::unique_ptr<Body>> bodies;
  int last_steps = 0;

  World() {
    dynamics.setGravity(btVector3(0, 0, -kGravity));
    // Deep, heavily loaded stacks jitter with the default 10 solver iterations.
    dynamics.getSolverInfo().m_numIterations = 30;
  }
  ~World() {
    for (auto& b : bodies) dynamics.removeRigidBody(b->body.get());
    for (auto& s : static_bodies) dynamics.removeRigidBody(s.get());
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

BulletSimulator::BulletSimulator(BulletConfig config) : config_(config) {
  config_.validate();
  // Bullet puts a body to sleep after gDeactivationTime (a process-wide setting, 2 s by
  // default) below its sleeping thresholds. Settled objects should sleep as soon as they count
  // as at rest, so stepping a full container stays cheap. Set once; the value never changes.
  static std::once_flag once;
  std::call_once(once, [] { gDeactivationTime = btScalar(0.1); });
}
BulletSimulator::~BulletSimulator() = default;

int BulletSimulator::last_settle_steps() const { return world_ ? world_->last_steps : 0; }

void BulletSimulator::step() {
  if (world_) world_->dynamics.stepSimulation(config_.time_step_s, 0, config_.time_step_s);
}

void BulletSimulator::wake_all() {
  if (!world_) return;
  for (auto& b : world_->bodies) b->body->activate(true);
}

void BulletSimulator::reset(const packing::PackingModel& model, const packing::PackingState&) {
  // A fresh world per episode: Bullet's caches and warm starts would otherwise carry over and
  // break determinism.
  world_ = std::make_unique<World>();
  const auto& c = model.config();
  const double t = 0.05;  // wall thickness
  // A floor much larger than the container, so objects that fall out come to rest outside.
  world_->add_static_box({1.0, 1.0, t}, {c.width_m / 2, c.length_m / 2, -t}, config_);
  world_->add_static_box({t, c.length_m / 2 + t, c.height_m / 2}, {-t, c.length_m / 2, c.height_m / 2}, config_);
  world_->add_static_box({t, c.length_m / 2 + t, c.height_m / 2}, {c.width_m + t, c.length_m / 2, c.height_m / 2}, config_);
  world_->add_static_box({c.width_m / 2, t, c.height_m / 2}, {c.width_m / 2, -t, c.height_m / 2}, config_);
  world_->add_static_box({c.width_m / 2, t, c.height_m / 2}, {c.width_m / 2, c.length_m + t, c.height_m / 2}, config_);
}

packing::StepOutcome BulletSimulator::place(const packing::PackingModel& model, packing::PackingState& state,
                                            const packing::Placement& placement) {
  if (!world_) throw_internal("BulletSimulator::place before reset");
  const auto& object = *model.object(placement.object).object;
  auto body = std::make_unique<World::Body>();
  body->object = placement.object;

  // The compound of the convex parts, re-centred on its principal axes.
  auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(object.convex_parts.size()));
  std::vector<btScalar> masses;
  std::vector<geometry::MassProperties> part_masses;
  double total_volume = 0;
  for (const auto& part : object.convex_parts) {
    part_masses.push_back(geometry::surface_mass_properties(part));
    total_volume += part_masses.back().volume_m3;
  }
  const double mass = std::max(model.object(placement.object).weight_kg, 1e-3);  // level 0 still has some mass
  // Each part is centred on its own centre of mass: Bullet combines the parts' masses at their
  // child origins, so the compound's centre of mass and inertia come out right.
  for (std::size_t k = 0; k < object.convex_parts.size(); ++k) {
    const auto& part = object.convex_parts[k];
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

  const Eigen::Isometry3d planned = packing::placement_pose(model, placement) * body->principal;
  body->planned_origin = planned.translation();
  Eigen::Isometry3d release = planned;
  release.translation().z() += config_.release_height_m;
  body->motion = std::make_unique<btDefaultMotionState>(to_bt(release));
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
  body->compound = std::move(compound);
  world_->dynamics.addRigidBody(body->body.get());
  world_->bodies.push_back(std::move(body));

  // Step until everything is at rest for rest_steps consecutive steps, or the limit.
  int calm = 0, steps = 0;
  while (steps < config_.max_steps && calm < config_.rest_steps) {
    world_->dynamics.stepSimulation(config_.time_step_s, 0, config_.time_step_s);
    ++steps;
    bool at_rest = true;
    for (const auto& b : world_->bodies) {
      if (b->fallen || !b->body->isActive()) continue;
      at_rest = at_rest && b->body->getLinearVelocity().length() < config_.rest_linear_m_s &&
                b->body->getAngularVelocity().length() < config_.rest_angular_rad_s;
    }
    calm = at_rest ? calm + 1 : 0;
  }
  world_->last_steps = steps;

  // Read back, count, and rebuild the heightmap from the settled parts.
  state.apply(model, placement);
  packing::StepOutcome outcome;
  const auto& c = model.config();
  std::vector<float> hc(c.cells(), 0.0f);
  const int nx = c.nx(), ny = c.ny();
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
    if (b.fallen) continue;
    // An object that settled within 2 mm and 1 degree of its plan keeps its planned maps:
    // rasterising a pose off by the collision margins would only add slivers at cell borders.
    const Eigen::Isometry3d planned_pose = packing::placement_pose(model, placed[i].placement);
    const double turn = Eigen::AngleAxisd(planned_pose.linear().transpose() * placed[i].pose.linear()).angle();
    if ((placed[i].pose.translation() - planned_pose.translation()).norm() < 2e-3 && turn < M_PI / 180) {
      const auto& planned_maps = model.object(b.object).orientations[static_cast<std::size_t>(placed[i].placement.orientation)].maps;
      b.maps = {placed[i].placement.x, placed[i].placement.y, placed[i].placement.z_m, planned_maps};
      b.has_maps = false;  // re-check next time: it may still be pushed
    } else if (!b.has_maps || !(now == b.mapped_at)) {
      const auto& parts = model.object(b.object).object->convex_parts;
      std::vector<geometry::TriangleMesh> world_parts;
      for (const auto& part : parts) world_parts.push_back(part.transformed(placed[i].pose));
      std::vector<const geometry::TriangleMesh*> pointers;
      for (const auto& part : world_parts) pointers.push_back(&part);
      b.maps = geometry::rasterize_on_grid(pointers, c.cell_m);
      b.mapped_at = now;
      b.has_maps = true;
    }
    const auto& m = b.maps;
    for (int u = 0; u < m.maps.nx; ++u) {
      const int x = m.x + u;
      if (x < 0 || x >= nx) continue;
      for (int v = 0; v < m.maps.ny; ++v) {
        const int y = m.y + v;
        if (y < 0 || y >= ny || !m.maps.covers(u, v)) continue;
        float& cell = hc[static_cast<std::size_t>(x) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y)];
        cell = std::max(cell, m.z + m.maps.top[m.maps.index(u, v)]);
      }
    }
  }
  state.set_heightmap(std::move(hc));
  return outcome;
}

std::optional<packing::SettledScene> BulletSimulator::settled_scene(const packing::PackingModel&,
                                                                    const packing::PackingState&) const {
  if (!world_) return std::nullopt;
  packing::SettledScene scene;
  for (const auto& b : world_->bodies) scene.footprints.push_back({b->maps.x, b->maps.y, b->maps.z, b->maps.maps});
  scene.contact_load_kg.assign(world_->bodies.size(), 0.0);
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
      if (nz > 0) scene.contact_load_kg[static_cast<std::size_t>(b)] += force * nz / kGravity;   // 0 rests on 1
      if (nz < 0) scene.contact_load_kg[static_cast<std::size_t>(a)] += force * -nz / kGravity;  // 1 rests on 0
    }
  }
  return scene;
}

std::unique_ptr<packing::Simulator> make_simulator(const std::string& physics, const BulletConfig& config) {
  if (physics == "none") return std::make_unique<packing::NoPhysics>();
  if (physics == "bullet") return std::make_unique<BulletSimulator>(config);
  throw_usage("unknown physics mode '" + physics + "' (known: none, bullet)");
}

}  // namespace opapack::sim

#include "opapack/cell/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "opapack/catalog/shapes.hpp"
#include "opapack/cell/identification.hpp"
#include "opapack/core/error.hpp"
#include "opapack/geometry/raster.hpp"
#include "opapack/packing/scene.hpp"

namespace opapack::cell {

void FaultRates::validate() const {
  for (const auto& [name, rate] : {std::pair{"occlusion", occlusion}, std::pair{"suction", suction}}) {
    if (!(rate >= 0 && rate < 1)) throw_usage(fmt::format("{} fault rate {} is outside [0, 1)", name, rate));
  }
}

void SimulatedCellConfig::validate() const {
  layout.validate();
  noise.validate();
  faults.validate();
  physics.validate();
  if (cups.empty()) throw_usage("the gripper has no suction cup");
  for (const auto& cup : cups) {
    if (!(cup.lip_radius_m > 0 && cup.lip_radius_m < 0.05)) throw_usage(fmt::format("cup lip radius {} m is outside (0, 0.05)", cup.lip_radius_m));
    if (!(cup.max_payload_kg > 0 && std::isfinite(cup.max_payload_kg))) throw_usage(fmt::format("cup payload {} kg must be positive", cup.max_payload_kg));
  }
  if (!(seal_tolerance_m > 0 && seal_tolerance_m < 0.02)) throw_usage(fmt::format("seal tolerance {} m is outside (0, 0.02)", seal_tolerance_m));
}

namespace {

// The distance along `direction` (unit) from `origin` to the first triangle of `mesh` at
// `world_from_mesh` (Moeller-Trumbore, both sides), or infinity.
double ray_distance(const geometry::TriangleMesh& mesh, const Eigen::Isometry3d& world_from_mesh, const Eigen::Vector3d& origin,
                    const Eigen::Vector3d& direction) {
  const Eigen::Isometry3d mesh_from_world = world_from_mesh.inverse();
  const Eigen::Vector3d o = mesh_from_world * origin, d = mesh_from_world.linear() * direction;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(f[0])];
    const Eigen::Vector3d e1 = mesh.vertices[static_cast<std::size_t>(f[1])] - a, e2 = mesh.vertices[static_cast<std::size_t>(f[2])] - a;
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d s = o - a;
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(q) / det;
    if (t > 0 && t < best) best = t;
  }
  return best;
}

// The pixel rectangle covering the middle `share` (per side) of a table rectangle in an image.
PixelRect pixels_over(const TableRect& rect, double share, const PinholeIntrinsics& k, const Eigen::Isometry3d& world_from_camera) {
  const Eigen::Vector2d c = rect.centre();
  const double hx = (rect.x1 - rect.x0) * share / 2, hy = (rect.y1 - rect.y0) * share / 2;
  double u0 = k.width, v0 = k.height, u1 = 0, v1 = 0;
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      const Eigen::Vector2d p = pixel_of(Eigen::Vector3d(c.x() + sx * hx, c.y() + sy * hy, 0.0), k, world_from_camera);
      u0 = std::min(u0, p.x()), v0 = std::min(v0, p.y()), u1 = std::max(u1, p.x()), v1 = std::max(v1, p.y());
    }
  }
  const auto clamp = [](double x, int hi) { return std::clamp(static_cast<int>(std::lround(x)), 0, hi); };
  return {clamp(u0, k.width), clamp(v0, k.height), clamp(u1, k.width), clamp(v1, k.height)};
}

}  // namespace

// Both cameras render the true scene with the sensor's noise; the buffer camera, which the arm
// passes under, also sees its reflection (the occlusion fault).
class SimulatedCell::Camera final : public DepthCamera {
 public:
  Camera(SimulatedCell& world, const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& world_from_camera, bool reflections)
      : world_(world), intrinsics_(intrinsics), world_from_camera_(world_from_camera), reflections_(reflections) {}
  const PinholeIntrinsics& intrinsics() const override { return intrinsics_; }
  const Eigen::Isometry3d& world_from_camera() const override { return world_from_camera_; }
  DepthImage capture() override {
    const auto& config = world_.config_;
    DepthImage image = render_depth(world_.scene(), intrinsics_, world_from_camera_);
    DepthNoise noise = config.sensor_noise ? config.noise : DepthNoise{0.0, 0.0, std::nullopt};
    if (reflections_) {
      std::vector<std::size_t> occupied;
      for (std::size_t r = 0; r < world_.regions_.size(); ++r) {
        if (world_.regions_[r]) occupied.push_back(r);
      }
      // The draws come in a fixed order whatever happens, so that a run is repeatable.
      const bool occlude = world_.rng_.uniform01() < config.faults.occlusion;
      const std::uint64_t pick = world_.rng_.next_u64();
      if (occlude && !occupied.empty()) {
        noise.occluded = pixels_over(config.layout.regions[occupied[pick % occupied.size()]], 0.8, intrinsics_, world_from_camera_);
        ++world_.log_.occlusions_injected;
      }
    }
    const std::uint64_t seed = world_.rng_.next_u64();
    if (noise.sigma_m > 0 || noise.dropout > 0 || noise.occluded) image = with_noise(image, noise, seed);
    return image;
  }

 private:
  SimulatedCell& world_;
  const PinholeIntrinsics& intrinsics_;
  const Eigen::Isometry3d& world_from_camera_;
  bool reflections_;
};

class SimulatedCell::SuctionGripper final : public Gripper {
 public:
  explicit SuctionGripper(SimulatedCell& world) : world_(world) {}

  const std::vector<SuctionCup>& cups() const override { return world_.config_.cups; }

  SuctionReading pick(const Eigen::Isometry3d& world_from_cup, std::size_t cup) override {
    auto& w = world_;
    if (w.held_) throw_internal("gripper: pick while holding an object");
    if (cup >= cups().size()) throw_internal(fmt::format("gripper: no cup {}", cup));
    ++w.log_.picks;
    const Eigen::Vector3d approach = world_from_cup.linear().col(2);
    // The cup comes down its axis: the first surface it meets is what it touches.
    constexpr double kStandoff = 0.03;
    const Eigen::Vector3d start = world_from_cup.translation() - kStandoff * approach;
    int touched = -1;
    double distance = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < w.regions_.size(); ++r) {
      if (!w.regions_[r]) continue;
      const double d = ray_distance(w.model_->object(w.regions_[r]->object).object->mesh, w.regions_[r]->pose, start, approach);
      if (d < distance) distance = d, touched = static_cast<int>(r);
    }
    const bool sealed = touched >= 0 && std::abs(distance - kStandoff) < 0.01 &&
                        lip_seals(*w.regions_[static_cast<std::size_t>(touched)], world_from_cup, start + distance * approach, cups()[cup].lip_radius_m);
    // Drawn on every pick, sealed or not, so that the draws do not depend on the geometry.
    const bool leak = w.rng_.uniform01() < w.config_.faults.suction;
    if (!sealed) {
      ++w.log_.seal_failures;
      return {3.0};
    }
    if (leak) {
      ++w.log_.suction_faults_injected;
      return {12.0};
    }
    const auto& object = *w.model_->object(w.regions_[static_cast<std::size_t>(touched)]->object).object;
    if (object.measured_mass_kg.value_or(object.weight_kg) > cups()[cup].max_payload_kg) {
      ++w.log_.slips;  // it drops back where it lay as the arm lifts
      return {15.0};
    }
    Eigen::Isometry3d contact = world_from_cup;
    contact.translation() = start + distance * approach;
    held_region_ = static_cast<std::size_t>(touched);
    w.held_ = w.regions_[held_region_];
    w.regions_[held_region_].reset();
    w.cup_from_held_ = contact.inverse() * w.held_->pose;
    return {70.0};
  }

  void place(const Eigen::Isometry3d& world_from_cup) override {
    auto& w = world_;
    if (!w.held_) throw_internal("gripper: place without an object");
    const std::size_t object = w.held_->object;
    const packing::PackingModel& model = *w.model_;
    const auto& container = model.config();
    Eigen::Isometry3d released = w.config_.layout.world_from_box().inverse() * world_from_cup * w.cup_from_held_;
    // Coming down vertically, it stops where its lowest point first meets what is in the box
    // (or the rim of a wall it overhangs).
    const geometry::GridMaps maps = packing::posed_maps(model, object, released);
    const auto& hc = w.box_.heightmap();
    float lift = -std::numeric_limits<float>::infinity();
    for (int i = 0; i < maps.maps.nx; ++i) {
      for (int j = 0; j < maps.maps.ny; ++j) {
        if (!maps.maps.covers(i, j)) continue;
        const int x = maps.x + i, y = maps.y + j;
        const bool inside = x >= 0 && y >= 0 && x < container.nx() && y < container.ny();
        const float below = inside ? hc[static_cast<std::size_t>(x) * static_cast<std::size_t>(container.ny()) + static_cast<std::size_t>(y)]
                                   : static_cast<float>(container.height_m);
        lift = std::max(lift, below - (maps.z + maps.maps.bottom[maps.maps.index(i, j)]));
      }
    }
    released.translation().z() += static_cast<double>(std::max(lift, -0.05f)) + w.config_.physics.release_height_m;
    // The world's record of the placement: the orientation of the true object nearest to how it
    // hangs, on the cell it hangs over. Its settled pose, read back by the physics, is the truth.
    const packing::Placement placement = packing::nearest_placement(model, object, released);
    const packing::StepOutcome outcome = w.physics_.place_released(model, w.box_, placement, released);
    w.log_.fallen += outcome.fallen;
    ++w.log_.placements;
    w.held_.reset();
    w.deliver(held_region_);
  }

  void retract() override {
    if (world_.held_) throw_internal("gripper: retract while holding an object");
  }

 private:
  // Whether the cup's lip, a circle about `contact` square to the approach, lies on the object's
  // surface within the seal tolerance all round.
  bool lip_seals(const Buffered& object, const Eigen::Isometry3d& world_from_cup, const Eigen::Vector3d& contact, double lip_radius_m) const {
    const auto& config = world_.config_;
    const Eigen::Matrix3d axes = world_from_cup.linear();
    const Eigen::Vector3d approach = axes.col(2);
    const auto& mesh = world_.model_->object(object.object).object->mesh;
    constexpr int kLipSamples = 12;
    constexpr double kReach = 0.02;
    for (int k = 0; k < kLipSamples; ++k) {
      const double angle = 2 * std::numbers::pi * k / kLipSamples;
      const Eigen::Vector3d lip = contact + lip_radius_m * (std::cos(angle) * axes.col(0) + std::sin(angle) * axes.col(1));
      const double d = ray_distance(mesh, object.pose, lip - kReach * approach, approach);
      if (!(std::abs(d - kReach) <= config.seal_tolerance_m)) return false;
    }
    return true;
  }

  SimulatedCell& world_;
  std::size_t held_region_ = 0;
};

SimulatedCell::SimulatedCell(const packing::PackingModel& model, std::vector<std::size_t> sequence, const SimulatedCellConfig& config)
    : model_(&model),
      config_((config.validate(), config)),
      sequence_(std::move(sequence)),
      box_(model, sequence_, 0),
      physics_(config.physics),
      rng_(Rng::derive_seed(config.seed, 0xce11)) {
  const auto& c = config_.layout.box;
  const Eigen::Vector3d o = config_.layout.box_origin;
  const double t = config_.layout.wall_m;
  fixtures_.push_back(catalog::shapes::box(2.0, 1.4, 0.02, {-0.8, -0.4, -0.02}));  // the table
  fixtures_.push_back(catalog::shapes::box(t, c.length_m + 2 * t, c.height_m, o + Eigen::Vector3d(-t, -t, 0)));
  fixtures_.push_back(catalog::shapes::box(t, c.length_m + 2 * t, c.height_m, o + Eigen::Vector3d(c.width_m, -t, 0)));
  fixtures_.push_back(catalog::shapes::box(c.width_m, t, c.height_m, o + Eigen::Vector3d(0, -t, 0)));
  fixtures_.push_back(catalog::shapes::box(c.width_m, t, c.height_m, o + Eigen::Vector3d(0, c.length_m, 0)));
  physics_.reset(model, box_);
  regions_.resize(config_.layout.regions.size());
  for (std::size_t r = 0; r < regions_.size(); ++r) deliver(r);
  buffer_camera_ = std::make_unique<Camera>(*this, config_.layout.buffer_intrinsics, config_.layout.buffer_camera, true);
  box_camera_ = std::make_unique<Camera>(*this, config_.layout.box_intrinsics, config_.layout.box_camera, false);
  gripper_ = std::make_unique<SuctionGripper>(*this);
}

SimulatedCell::~SimulatedCell() = default;

DepthCamera& SimulatedCell::buffer_camera() { return *buffer_camera_; }
DepthCamera& SimulatedCell::box_camera() { return *box_camera_; }
Gripper& SimulatedCell::gripper() { return *gripper_; }

std::optional<std::size_t> SimulatedCell::region_object(int region) const {
  if (region < 0 || static_cast<std::size_t>(region) >= regions_.size() || !regions_[static_cast<std::size_t>(region)]) return std::nullopt;
  return regions_[static_cast<std::size_t>(region)]->object;
}

const Eigen::Isometry3d& SimulatedCell::region_pose(int region) const {
  if (!region_object(region)) throw_internal(fmt::format("cell region {} is empty", region));
  return regions_[static_cast<std::size_t>(region)]->pose;
}

std::optional<std::vector<double>> SimulatedCell::contact_loads() { return physics_.contact_loads(*model_, box_); }

void SimulatedCell::deliver(std::size_t region) {
  if (next_ >= sequence_.size()) return;
  const std::size_t object = sequence_[next_++];
  const catalog::CatalogObject& o = *model_->object(object).object;
  // A stable pose by its probability among the four most probable, anywhere in the region where
  // its footprint stays 1 cm inside.
  const std::size_t poses = std::min<std::size_t>(4, o.poses.size());
  double total = 0;
  for (std::size_t p = 0; p < poses; ++p) total += o.poses[p].probability;
  double draw = rng_.uniform01() * total;
  std::size_t pose = 0;
  while (pose + 1 < poses && draw >= o.poses[pose].probability) draw -= o.poses[pose++].probability;
  // A random yaw, drawn again (up to 12 times) while the footprint does not fit the region; a
  // long object may fit only across the diagonal. Failing that, the yaw of a half turn's 24 that
  // overhangs least.
  const TableRect& rect = config_.layout.regions[region];
  const Eigen::Vector2d size(rect.x1 - rect.x0, rect.y1 - rect.y0);
  double yaw = 0;
  Eigen::Vector2d free = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  for (int attempt = 0; attempt < 36 && free.minCoeff() < 0; ++attempt) {
    // Random draws first, then every 15 degrees of a half turn.
    const double candidate = attempt < 12 ? rng_.uniform(0.0, 2 * std::numbers::pi) : (attempt - 12) * std::numbers::pi / 24;
    const Eigen::Isometry3d at_origin = resting_pose(o, pose, candidate, Eigen::Vector2d::Zero());
    Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), high = -low;
    for (const auto& v : o.mesh.vertices) {
      const Eigen::Vector3d p = at_origin * v;
      low = low.cwiseMin(p.head<2>());
      high = high.cwiseMax(p.head<2>());
    }
    const Eigen::Vector2d room = size - (high - low) - Eigen::Vector2d::Constant(0.02);
    if (room.minCoeff() > free.minCoeff()) free = room, yaw = candidate;
  }
  Eigen::Vector2d centre = rect.centre();
  const double dx = rng_.uniform(-0.5, 0.5), dy = rng_.uniform(-0.5, 0.5);
  if (free.x() > 0) centre.x() += dx * free.x();
  if (free.y() > 0) centre.y() += dy * free.y();
  regions_[region] = Buffered{object, resting_pose(o, pose, yaw, centre)};
}

std::vector<PosedMesh> SimulatedCell::scene() const {
  std::vector<PosedMesh> scene;
  for (const auto& f : fixtures_) scene.emplace_back(f);
  for (const auto& r : regions_) {
    if (r) scene.emplace_back(model_->object(r->object).object->mesh, r->pose);
  }
  const Eigen::Isometry3d world_from_box = config_.layout.world_from_box();
  for (const auto& p : box_.placed()) scene.emplace_back(model_->object(p.placement.object).object->mesh, world_from_box * p.pose);
  return scene;
}

}  // namespace opapack::cell

#include "opapack/cell/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "opapack/core/error.hpp"

namespace opapack::cell {

void PipelineConfig::validate() const {
  if (!(nominal_fill > 0 && nominal_fill <= 1)) throw_usage(fmt::format("pipeline nominal_fill {} is outside (0, 1]", nominal_fill));
  if (max_rescans < 0 || max_rescans > 100) throw_usage(fmt::format("pipeline max_rescans {} is outside 0..100", max_rescans));
  if (max_pick_attempts < 1 || max_pick_attempts > 100) {
    throw_usage(fmt::format("pipeline max_pick_attempts {} is outside 1..100", max_pick_attempts));
  }
  if (max_failed_steps < 1 || max_failed_steps > 100) throw_usage(fmt::format("pipeline max_failed_steps {} is outside 1..100", max_failed_steps));
  if (!(reachable_tilt_deg > 0 && reachable_tilt_deg < 90)) {
    throw_usage(fmt::format("pipeline reachable_tilt_deg {} is outside (0, 90)", reachable_tilt_deg));
  }
}

const char* to_string(StepLog::Status status) {
  switch (status) {
    case StepLog::Status::kPlaced: return "placed";
    case StepLog::Status::kNoPlacement: return "no_placement";
    case StepLog::Status::kBufferEmpty: return "buffer_empty";
    case StepLog::Status::kPickFailed: return "pick_failed";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

Eigen::Vector3d centroid_of(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  return points.empty() ? c : Eigen::Vector3d(c / static_cast<double>(points.size()));
}

}  // namespace

Eigen::Isometry3d cup_pose_at(const PickPoint& pick) {
  const Eigen::Vector3d z = -pick.normal.normalized();
  // Any x square to the approach will do for a round cup; this one is the world's x made square.
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - z.y() * z;
  x.normalize();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = z.cross(x);
  t.linear().col(2) = z;
  t.translation() = pick.point;
  return t;
}

CellPipeline::CellPipeline(const packing::PackingModel& model, const CellLayout& layout, DepthCamera& buffer_camera, DepthCamera& box_camera,
                           Gripper& gripper, const Identifier& identifier, PoseEstimator& estimator, packing::Policy& planner,
                           const PipelineConfig& config)
    : model_(&model),
      layout_(&layout),
      buffer_camera_(&buffer_camera),
      box_camera_(&box_camera),
      gripper_(&gripper),
      identifier_(&identifier),
      estimator_(&estimator),
      planner_(&planner),
      config_(config),
      belief_(model, {}, 0) {
  config_.validate();
  layout.validate();
  const auto& c = model.config();
  if (c.nx() != layout.box.nx() || c.ny() != layout.box.ny()) {
    throw_usage(fmt::format("cell box grid {} x {} is not the packing model's {} x {}", layout.box.nx(), layout.box.ny(), c.nx(), c.ny()));
  }
  reset();
}

void CellPipeline::reset() {
  belief_ = packing::PackingState(*model_, {}, 0);
  regions_.assign(layout_->regions.size(), std::nullopt);
  // Policies size their scratch for the buffer they see at reset: a full one, one per region.
  std::vector<packing::BufferEntry> full;
  for (std::size_t r = 0; r < regions_.size(); ++r) full.push_back({model_->indices().front(), ~std::uint64_t{0} - r});
  belief_.set_buffer(full);
  planner_->reset(*model_, belief_);
  belief_.set_buffer({});
}

std::vector<RegionScan> CellPipeline::scan_buffer(StepLog& log, DepthImage& image) {
  image = buffer_camera_->capture();
  std::vector<RegionScan> scans = scan_regions(image, *layout_);
  const auto incomplete = [&](const std::vector<RegionScan>& s) {
    return std::any_of(s.begin(), s.end(), [&](const RegionScan& r) { return r.incomplete(config_.nominal_fill); });
  };
  while (incomplete(scans) && log.rescans < config_.max_rescans) {
    ++log.rescans;
    image = buffer_camera_->capture();
    scans = scan_regions(image, *layout_);
  }
  log.scan_complete = !incomplete(scans);
  return scans;
}

StepLog CellPipeline::step() {
  StepLog log;
  DepthImage buffer_image;
  const std::vector<RegionScan> scans = scan_buffer(log, buffer_image);
  if (config_.keep_frames) {
    log.frames = std::make_shared<StepFrames>();
    log.frames->buffer = buffer_image;
    for (const RegionScan& scan : scans) log.frames->region_state.push_back(scan.incomplete(config_.nominal_fill) ? 2 : scan.occupied() ? 1 : 0);
    log.frames->region_label.resize(scans.size());
  }

  // Stages 1 and 2, for the regions whose scan changed: a buffered object stays where it is
  // until it is picked, so its identity and pose are kept while its cloud stays the same.
  std::vector<int> slot_region;
  std::vector<packing::BufferEntry> buffer;
  for (const RegionScan& scan : scans) {
    auto& known = regions_[static_cast<std::size_t>(scan.region)];
    if (scan.incomplete(config_.nominal_fill)) continue;  // not trusted this step
    if (!scan.occupied()) {
      known.reset();
      continue;
    }
    const Eigen::Vector3d centroid = centroid_of(scan.object_points);
    const double count_change = std::abs(static_cast<double>(scan.object_points.size()) - static_cast<double>(known ? known->points : 0));
    const bool same = known && (centroid - known->centroid).norm() < 0.005 && count_change < 0.1 * static_cast<double>(known->points);
    if (!same) {
      RegionBelief belief;
      belief.points = scan.object_points.size();
      belief.centroid = centroid;
      belief.object_points = scan.object_points;
      auto start = Clock::now();
      belief.identification = identifier_->identify(scan.object_points);
      log.identify_s += seconds_since(start);
      start = Clock::now();
      belief.pose = estimator_->estimate(scan.object_points, belief.identification.catalog_index);
      log.pose_s += seconds_since(start);
      belief.serial = next_serial_++;
      known = std::move(belief);
    }
    if (log.frames) log.frames->region_label[static_cast<std::size_t>(scan.region)] = model_->catalog().objects()[known->identification.catalog_index].id;
    if (!known->pose.found || !model_->has(known->identification.catalog_index)) continue;
    slot_region.push_back(scan.region);
    buffer.push_back({known->identification.catalog_index, known->serial});
  }
  if (buffer.empty()) {
    log.status = StepLog::Status::kBufferEmpty;
    return log;
  }
  belief_.set_buffer(buffer);

  // Stage 3: a suction cup from above can turn an object about the vertical only, so each
  // object's reachable orientations are those that keep it on the face it lies on.
  const double min_cos = std::cos(config_.reachable_tilt_deg * std::numbers::pi / 180);
  std::vector<std::vector<char>> reachable(buffer.size());
  for (std::size_t s = 0; s < buffer.size(); ++s) {
    const auto& pose = regions_[static_cast<std::size_t>(slot_region[s])]->pose.world_from_model;
    const Eigen::Vector3d up = pose.linear().transpose() * Eigen::Vector3d::UnitZ();  // world up in the object frame
    for (const auto& o : model_->object(buffer[s].object).orientations) {
      reachable[s].push_back((o.rotation.transpose() * Eigen::Vector3d::UnitZ()).dot(up) >= min_cos ? 1 : 0);
    }
  }
  // Stage 4 follows the plan's best choice; when no pick holds its object, the object is left
  // out and the planner asked again.
  // Objects that no pick held before come last: first without them, then with those that
  // failed once; never those that failed max_failed_steps times.
  const auto failed_steps = [&](std::size_t slot) { return regions_[static_cast<std::size_t>(slot_region[slot])]->failed_steps; };
  std::vector<char> left_out(buffer.size(), 0), tried_now(buffer.size(), 0);
  for (std::size_t slot = 0; slot < buffer.size(); ++slot) left_out[slot] = failed_steps(slot) > 0 ? 1 : 0;
  const packing::ChoiceFilter admissible = [&](std::size_t slot, const packing::Placement& p) {
    return left_out[slot] == 0 && reachable[slot][static_cast<std::size_t>(p.orientation)] != 0;
  };
  for (;;) {
    auto start = Clock::now();
    planner_->rank(*model_, belief_, 1, admissible, choices_);
    log.plan_s += seconds_since(start);
    if (choices_.empty()) {
      bool second_chance = false;
      for (std::size_t slot = 0; slot < buffer.size(); ++slot) {
        if (left_out[slot] != 0 && tried_now[slot] == 0 && failed_steps(slot) < config_.max_failed_steps) {
          left_out[slot] = 0;
          second_chance = true;
        }
      }
      if (second_chance) continue;
      log.status = log.pick_attempts > 0 ? StepLog::Status::kPickFailed : StepLog::Status::kNoPlacement;
      return log;
    }
    const packing::ScoredChoice choice = choices_.front();
    const int region = slot_region[choice.buffer_slot];
    RegionBelief& object = *regions_[static_cast<std::size_t>(region)];
    log.region = region;
    log.identified = object.identification.catalog_index;
    log.identification_distance = object.identification.distance;
    log.pose = object.pose;
    log.placement = choice.placement;
    const auto& catalog_object = *model_->object(object.identification.catalog_index).object;
    const Eigen::Vector3d centre = object.pose.world_from_model * catalog_object.mass.center_of_mass_m;
    // Cups that can lift the object (by its catalog weight), widest first; per cup the patches
    // tried so far.
    const auto& cups = gripper_->cups();
    std::vector<std::vector<Eigen::Vector3d>> tried(cups.size());
    std::vector<Eigen::Vector3d> points = object.object_points;
    const double weight = catalog_object.measured_mass_kg.value_or(catalog_object.weight_kg);
    for (int attempt = 0; attempt < config_.max_pick_attempts; ++attempt) {
      start = Clock::now();
      // The flattest patch not tried yet for the widest cup that fits one: after a failure, a
      // different patch, or a narrower cup. When every patch has been tried, one tried once is
      // tried again: a cup that sealed and then lost its vacuum may hold there the next time.
      std::optional<PickPoint> pick;
      std::size_t cup = 0;
      for (std::size_t most_tries = 0; most_tries < 2 && !pick; ++most_tries) {
        for (cup = 0; cup < cups.size() && !pick; ++cup) {
          if (weight > cups[cup].max_payload_kg) continue;
          for (const PickPoint& p : pick_points(points, centre, 4 + tried[cup].size(), 0.06, cups[cup].lip_radius_m + 0.001)) {
            const auto tries = std::count_if(tried[cup].begin(), tried[cup].end(), [&](const Eigen::Vector3d& t) { return (t - p.point).norm() < 0.012; });
            if (static_cast<std::size_t>(tries) <= most_tries) {
              pick = p;
              break;
            }
          }
        }
      }
      log.grasp_s += seconds_since(start);
      if (!pick) break;
      --cup;
      tried[cup].push_back(pick->point);
      ++log.pick_attempts;
      const Eigen::Isometry3d cup_pose = cup_pose_at(*pick);
      if (gripper_->pick(cup_pose, cup).vacuum_kpa >= kSealedVacuumKpa) {
        gripper_->place(cup_target(object, choice.placement, cup_pose));
        regions_[static_cast<std::size_t>(region)].reset();
        belief_.apply(*model_, choice.placement);
        const DepthImage box_image = box_camera_->capture();
        belief_.set_heightmap(box_heightmap(box_image, *layout_, belief_.heightmap()));
        log.status = StepLog::Status::kPlaced;
        if (log.frames) {
          log.frames->box = box_image;
          log.frames->pick_point = pick->point;
          log.frames->lip_radius_m = cups[cup].lip_radius_m;
          const Eigen::Isometry3d planned = layout_->world_from_box() * packing::placement_pose(*model_, choice.placement);
          for (const auto& v : catalog_object.mesh.vertices) {
            log.frames->estimated_model.push_back(log.pose.world_from_model * v);
            log.frames->planned_model.push_back(planned * v);
          }
        }
        return log;
      }
      // Low vacuum: retract, look again, and try another patch of the fresh scan.
      gripper_->retract();
      const std::vector<RegionScan> again = scan_regions(buffer_camera_->capture(), *layout_);
      ++log.rescans;
      const RegionScan& fresh = again[static_cast<std::size_t>(region)];
      if (fresh.occupied() && !fresh.incomplete(config_.nominal_fill)) points = fresh.object_points;
    }
    left_out[choice.buffer_slot] = 1;
    tried_now[choice.buffer_slot] = 1;
    ++object.failed_steps;
  }
}

std::size_t CellPipeline::unpickable() const {
  return static_cast<std::size_t>(std::count_if(regions_.begin(), regions_.end(), [&](const std::optional<RegionBelief>& r) {
    return r && r->failed_steps >= config_.max_failed_steps;
  }));
}

Eigen::Isometry3d CellPipeline::cup_target(const RegionBelief& region, const packing::Placement& placement, const Eigen::Isometry3d& cup_at_pick) const {
  const Eigen::Isometry3d& estimated = region.pose.world_from_model;
  const Eigen::Isometry3d planned = packing::placement_pose(*model_, placement);  // container frame
  // Turned about the vertical only: the yaw that brings the object as it lies closest to the
  // planned orientation.
  const Eigen::Matrix3d turn = planned.linear() * estimated.linear().transpose();
  const double yaw = std::atan2(turn(1, 0) - turn(0, 1), turn(0, 0) + turn(1, 1));
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * estimated.linear();
  const auto& object = *model_->object(placement.object).object;
  // Over the planned footprint: the centre of mass where the plan has it, the lowest point at
  // the planned height.
  const Eigen::Vector3d com = object.mass.center_of_mass_m;
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& v : object.mesh.vertices) lowest = std::min(lowest, (rotation * v).z());
  Eigen::Isometry3d release = Eigen::Isometry3d::Identity();
  release.linear() = rotation;
  const Eigen::Vector3d planned_com = planned * com;
  release.translation() = Eigen::Vector3d(planned_com.x(), planned_com.y(), 0) - Eigen::Vector3d((rotation * com).x(), (rotation * com).y(), 0);
  release.translation().z() = static_cast<double>(placement.z_m) - lowest;
  return layout_->world_from_box() * release * estimated.inverse() * cup_at_pick;
}

}  // namespace opapack::cell

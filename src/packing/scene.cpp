#include "opapack/packing/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "opapack/core/error.hpp"
#include "opapack/packing/metrics.hpp"
#include "opapack/packing/property_maps.hpp"

namespace opapack::packing {

Placement nearest_placement(const PackingModel& model, std::size_t object, const Eigen::Isometry3d& pose) {
  const auto& container = model.config();
  const auto& orientations = model.object(object).orientations;
  std::size_t nearest = 0;
  double best = -2;
  for (std::size_t o = 0; o < orientations.size(); ++o) {
    const double alignment = (orientations[o].rotation.transpose() * pose.linear()).trace();
    if (alignment > best) best = alignment, nearest = o;
  }
  const auto& orientation = orientations[nearest];
  const auto cell_of = [&](double offset, int cells, int footprint) {
    return std::clamp(static_cast<int>(std::lround(offset / container.cell_m)), 0, std::max(0, cells - footprint));
  };
  Placement placement;
  placement.object = object;
  placement.orientation = static_cast<int>(nearest);
  placement.x = cell_of(pose.translation().x() - orientation.translation.x(), container.nx(), orientation.maps.nx);
  placement.y = cell_of(pose.translation().y() - orientation.translation.y(), container.ny(), orientation.maps.ny);
  placement.z_m = static_cast<float>(pose.translation().z() - orientation.translation.z());
  return placement;
}

nlohmann::json pose_json(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d t = pose.translation();
  return {{"translation_m", {t.x(), t.y(), t.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

geometry::GridMaps posed_maps(const PackingModel& model, std::size_t object, const Eigen::Isometry3d& pose) {
  const auto& parts = model.object(object).object->convex_parts;
  std::vector<geometry::TriangleMesh> posed;
  posed.reserve(parts.size());
  for (const auto& part : parts) posed.push_back(part.transformed(pose));
  std::vector<const geometry::TriangleMesh*> surfaces;
  for (const auto& part : posed) surfaces.push_back(&part);
  return geometry::rasterize_on_grid(surfaces, model.config().cell_m);
}

std::vector<float> scene_heightmap(const PackingModel& model, const std::vector<PlacedObject>& placed) {
  const auto& c = model.config();
  std::vector<float> hc(c.cells(), 0.0f);
  for (const auto& p : placed) {
    if (p.inside) raise_to_top(footprint_of(model, p), c.nx(), c.ny(), 1.0f, hc.data());
  }
  return hc;
}

PackingState state_from_scene(const PackingModel& model, const std::vector<PosedObject>& placed, const std::vector<std::size_t>& buffer) {
  for (const auto& p : placed) {
    if (!model.has(p.object)) throw_internal("state_from_scene: a placed object the model was not built for");
  }
  PackingState state(model, buffer, buffer.size());
  auto& objects = state.placed_mutable();
  for (const auto& p : placed) {
    PlacedObject object;
    object.placement = nearest_placement(model, p.object, p.pose);
    object.pose = p.pose;
    const Eigen::Isometry3d planned = placement_pose(model, object.placement);
    const double turn = Eigen::AngleAxisd(planned.linear().transpose() * p.pose.linear()).angle();
    if ((planned.translation() - p.pose.translation()).norm() >= 2e-3 || turn >= std::numbers::pi / 180) {
      object.settled_maps = std::make_shared<const geometry::GridMaps>(posed_maps(model, p.object, p.pose));
    }
    objects.push_back(std::move(object));
  }
  state.set_heightmap(scene_heightmap(model, objects));
  return state;
}

}  // namespace opapack::packing

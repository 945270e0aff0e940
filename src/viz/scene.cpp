#include "opapack/viz/scene.hpp"

#include <algorithm>
#include <map>

namespace opapack::viz {

PackedScene packed_scene(const packing::PackingModel& model, const packing::EpisodeResult& episode,
                         const packing::MetricsConfig& config) {
  const auto& placed = episode.final_state.placed();
  const auto graph = packing::scene_support_graph(model, placed, config.contact_tolerance_m);
  PackedScene scene;
  const auto& container = model.config();
  scene.container_m = {container.width_m, container.length_m, container.height_m};
  std::map<std::size_t, std::size_t> mesh_of;  // catalog index -> mesh
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const auto& p = placed[i];
    const packing::ObjectModel& om = model.object(p.placement.object);
    const auto [slot, added] = mesh_of.try_emplace(p.placement.object, scene.meshes.size());
    if (added) scene.meshes.push_back(&om.object->mesh);
    SceneObject object;
    object.id = om.object->id;
    object.name = om.object->name;
    object.mesh = slot->second;
    for (const auto flag : properties::kAllFlags) {
      if (om.object->properties.get(flag)) object.properties.emplace_back(properties::flag_name(flag));
    }
    object.weight_kg = om.weight_kg;
    object.load_kg = graph.load_kg[i];
    object.inside = p.inside;
    object.planned_pose = packing::placement_pose(model, p.placement);
    if (episode.contact_load_kg) object.settled_pose = p.pose;  // a physics simulator settled the scene
    scene.objects.push_back(std::move(object));
  }
  for (const auto& pair : packing::close_pairs(model, placed, config.close_distance_m)) {
    if (pair.avoidance_mask != 0) {
      scene.close_avoidance_pairs.push_back({static_cast<std::size_t>(pair.a), static_cast<std::size_t>(pair.b), pair.distance_m});
    }
  }
  return scene;
}

nlohmann::json pose_json(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d t = pose.translation();
  return {{"translation_m", {t.x(), t.y(), t.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

unsigned property_colour(const std::vector<std::string>& properties) {
  static const std::pair<const char*, unsigned> kColours[] = {
      {"fragile", 0xe6c229},  {"sharp", 0xd7263d},   {"soft", 0xf49ac1},
      {"medicine", 0x1b998b}, {"edible", 0x7cb518},  {"household_chemical", 0x2e86de},
      {"ignition", 0xff7f11}, {"flammable", 0x8e44ad}};
  for (const auto& [flag, colour] : kColours) {
    if (std::find(properties.begin(), properties.end(), flag) != properties.end()) return colour;
  }
  return 0x9aa0a6;
}

}  // namespace opapack::viz

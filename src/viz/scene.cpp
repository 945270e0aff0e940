#include "opapack/viz/scene.hpp"

#include <algorithm>
#include <map>

#include "opapack/core/error.hpp"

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

PackedScene packed_scene(const packing::PackingModel& model, const std::vector<packing::EpisodeResult>& boxes,
                         const packing::MetricsConfig& config) {
  if (boxes.empty()) throw_internal("packed_scene: no boxes");
  PackedScene scene = packed_scene(model, boxes.front(), config);
  const double pitch = scene.container_m[0] * 1.2;
  std::map<const geometry::TriangleMesh*, std::size_t> mesh_of;
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) mesh_of[scene.meshes[m]] = m;
  for (std::size_t b = 1; b < boxes.size(); ++b) {
    const PackedScene box = packed_scene(model, boxes[b], config);
    const double offset = pitch * static_cast<double>(b);
    scene.box_offsets_x_m.push_back(offset);
    const Eigen::Isometry3d shift(Eigen::Translation3d(offset, 0, 0));
    const std::size_t first = scene.objects.size();
    for (SceneObject object : box.objects) {
      const auto* mesh = box.meshes[object.mesh];
      const auto [slot, added] = mesh_of.try_emplace(mesh, scene.meshes.size());
      if (added) scene.meshes.push_back(mesh);
      object.mesh = slot->second;
      object.planned_pose = shift * object.planned_pose;
      if (object.settled_pose) object.settled_pose = shift * *object.settled_pose;
      scene.objects.push_back(std::move(object));
    }
    for (const auto& pair : box.close_avoidance_pairs) scene.close_avoidance_pairs.push_back({first + pair.a, first + pair.b, pair.distance_m});
  }
  return scene;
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

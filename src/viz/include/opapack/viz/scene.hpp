#pragma once
/// @file
/// A packed sequence as the viewer, the glTF export and the offscreen renderer see it, built
/// once from the model and the episode. Container frame: x along the width, y along the length,
/// z up, metres; poses map the object frame to the container frame.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "opapack/packing/metrics.hpp"

namespace opapack::viz {

struct SceneObject {
  std::string id, name;
  std::size_t mesh = 0;                 ///< index into PackedScene::meshes
  std::vector<std::string> properties;  ///< flag names, in properties::kAllFlags order
  double weight_kg = 0;
  double load_kg = 0;  ///< the weight it carries in the final scene
  bool inside = true;  ///< false once it fell out (physics)
  Eigen::Isometry3d planned_pose = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> settled_pose;  ///< when the episode was simulated
  /// The pose of the final scene: settled when simulated, else planned.
  const Eigen::Isometry3d& final_pose() const { return settled_pose ? *settled_pose : planned_pose; }
};

struct ScenePair {
  std::size_t a = 0, b = 0;  ///< indices into PackedScene::objects
  double distance_m = 0;
};

struct PackedScene {
  std::array<double, 3> container_m{};              ///< W, L, H
  std::vector<const geometry::TriangleMesh*> meshes;  ///< one per distinct catalog object, object frame; owned by the catalog
  std::vector<SceneObject> objects;                 ///< in placement order
  std::vector<ScenePair> close_avoidance_pairs;     ///< avoidance pairs within d_close at the end
  /// x of each box's container frame in the scene, metres: boxes stand side by side along x, a
  /// fifth of the width apart, and each object's poses are its box's shifted by its offset.
  std::vector<double> box_offsets_x_m{0.0};
  /// The scene's extent along x: from 0 to the far wall of the last box.
  double width_m() const { return box_offsets_x_m.back() + container_m[0]; }
};

/// The scene of `episode`. Keeps pointers to the catalog's meshes: the catalog must outlive it.
PackedScene packed_scene(const packing::PackingModel& model, const packing::EpisodeResult& episode,
                         const packing::MetricsConfig& config);

/// The boxes of a packing into several boxes side by side (box_offsets_x_m), in opening order.
PackedScene packed_scene(const packing::PackingModel& model, const std::vector<packing::EpisodeResult>& boxes,
                         const packing::MetricsConfig& config);

/// The colour of an object (0xRRGGBB): its first property in the order fragile, sharp, soft,
/// medicine, edible, household chemical, ignition, flammable; grey with none of these. The
/// viewer page uses the same table.
unsigned property_colour(const std::vector<std::string>& properties);

}  // namespace opapack::viz

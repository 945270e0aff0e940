#pragma once
/// @file
/// States from scenes: objects at arbitrary poses (read back from a physics scene, a robot cell
/// or a client that packs a real box) turned into the grid a policy plans on.

#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "opapack/geometry/raster.hpp"
#include "opapack/packing/state.hpp"

namespace opapack::packing {

/// An object of the model at a pose: object frame -> container frame (metres; the container
/// frame's origin is the inner floor corner, z up).
struct PosedObject {
  std::size_t object = 0;  ///< catalog index
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// A pose as JSON, the form pack results, viewer scenes and the planning service use:
/// {translation_m: [x, y, z], quaternion_wxyz: [w, x, y, z]}.
nlohmann::json pose_json(const Eigen::Isometry3d& pose);

/// The placement nearest to an object's pose: the orientation whose rotation is nearest to the
/// pose's (largest trace of R_o^T R), the footprint cell nearest to where the pose puts it
/// (clamped to the grid) and the height of its lowest point.
Placement nearest_placement(const PackingModel& model, std::size_t object, const Eigen::Isometry3d& pose);

/// The maps of an object's convex parts at a pose on the container grid (its footprint may
/// reach outside the grid).
geometry::GridMaps posed_maps(const PackingModel& model, std::size_t object, const Eigen::Isometry3d& pose);

/// The container heightmap (nx x ny, row-major over x, metres) of placed objects: over every
/// cell, the highest top of the footprints covering it (footprint_of: settled maps where a
/// simulator recorded them); objects that fell out and cells outside the grid are left out.
std::vector<float> scene_heightmap(const PackingModel& model, const std::vector<PlacedObject>& placed);

/// A state holding `placed` at their poses, in order, with `buffer` (catalog indices) in its
/// buffer and nothing left to come. An object whose pose is within 2 mm and 1 degree of its
/// nearest placement's is planned as at that placement; any other keeps its own maps
/// (PlacedObject::settled_maps). Poses are taken as given: nothing checks that objects rest.
/// @throws Error(kInternal) for an object the model was not built for (callers check ids).
PackingState state_from_scene(const PackingModel& model, const std::vector<PosedObject>& placed, const std::vector<std::size_t>& buffer);

}  // namespace opapack::packing

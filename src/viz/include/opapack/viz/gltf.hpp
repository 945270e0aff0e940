#pragma once
/// @file
/// The final packed scene as binary glTF 2.0 (.glb), for Blender, three.js or any glTF tool.
///
/// glTF is y-up: a root node "container" carries the rotation of -90 deg about x, which maps
/// opapack's z-up container frame onto it, so every child keeps container coordinates. Under it: "container_edges" (the box's 12 edges, a LINES mesh) and one node per
/// placed object, in placement order, named "<placement>_<object id>", at its final pose (settled
/// in physics mode), with one mesh per distinct catalog object coloured by property
/// (scene.hpp). Node extras: id, name, properties, weight_kg, load_kg, inside, placement and
/// close_to (placements of the avoidance partners within d_close). Scene extras: format
/// "opapack-scene", method, container_m and the metrics given.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "opapack/geometry/mesh.hpp"
#include "opapack/viz/scene.hpp"

namespace opapack::viz {

/// Writes the scene as a .glb file, atomically.
/// @throws Error(kOutput) naming the file when it cannot be written.
void write_glb(const PackedScene& scene, const std::string& method, const nlohmann::json& metrics,
               const std::filesystem::path& path);

/// Writes one mesh (metres) as a .glb file, atomically: one node `name` with a triangle mesh in
/// the mesh's own frame, not rotated to y-up, so that reading it back gives the same
/// coordinates (`catalog export --format glb`).
/// @throws Error(kOutput) naming the file when it cannot be written.
void write_mesh_glb(const geometry::TriangleMesh& mesh, const std::filesystem::path& path, const std::string& name);

}  // namespace opapack::viz

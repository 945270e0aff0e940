#pragma once
/// @file
/// The packing viewer: one self-contained HTML page (three.js is bundled into it when opapack
/// is built, so opening it needs no network) showing the container and the packed objects,
/// coloured by property, with a placement slider, the avoidance pairs that ended within
/// d_close, a hover card per object, a legend and the sequence's metrics. docs/viewer.md has
/// the page's scene format.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "opapack/viz/scene.hpp"

namespace opapack::viz {

/// The scene as the page reads it (scene.hpp has the frames):
///  - container.size_m [W, L, H];
///  - meshes: one per distinct catalog object, object frame: positions (float32 x, y, z) and
///    indices (uint32, three per triangle), little-endian, base64;
///  - objects, in placement order: id, name, mesh (index), properties (flag names), weight_kg,
///    load_kg (the weight it carries in the final scene), inside, planned_pose and, when the
///    episode was simulated, settled_pose ({translation_m [3], quaternion_wxyz [4]});
///  - close_pairs: [a, b, distance_m] for the avoidance pairs within d_close at the end;
///  - metrics: `metrics` as given; method and title.
nlohmann::json viewer_scene(const PackedScene& scene, const nlohmann::json& metrics, const std::string& method,
                            const std::string& title);

/// Whether this build has the viewer page: false when opapack was configured with
/// -DOPAPACK_BUILD_VIEWER=OFF (no npm at build time), which leaves the page's script out.
bool viewer_available();

/// The page: the viewer template with `scene` and the bundled script inlined.
/// @throws Error(kUsage) when !viewer_available().
std::string viewer_html(const nlohmann::json& scene);

/// Writes viewer_html(scene) atomically.
/// @throws Error(kUsage) when !viewer_available().
/// @throws Error(kOutput) naming the file when it cannot be written.
void write_viewer_html(const nlohmann::json& scene, const std::filesystem::path& path);

}  // namespace opapack::viz

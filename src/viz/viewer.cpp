#include "opapack/viz/viewer.hpp"

#include <bit>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/text.hpp"
#include "opapack/packing/scene.hpp"

namespace opapack::viz {
#if OPAPACK_HAVE_VIEWER
namespace detail {
extern const char* const kViewerTemplate;
extern const char* const kViewerBundle;
}  // namespace detail
#endif

namespace {

// The page decodes with typed arrays, which use the machine's byte order: the format is
// little-endian, as every machine opapack targets.
static_assert(std::endian::native == std::endian::little, "the viewer's mesh encoding assumes a little-endian host");

nlohmann::json mesh_json(const geometry::TriangleMesh& mesh) {
  std::vector<float> positions;
  positions.reserve(mesh.vertices.size() * 3);
  for (const auto& v : mesh.vertices) {
    for (int d = 0; d < 3; ++d) positions.push_back(static_cast<float>(v[d]));
  }
  std::vector<std::uint32_t> indices;
  indices.reserve(mesh.faces.size() * 3);
  for (const auto& f : mesh.faces) {
    for (const int i : f) indices.push_back(static_cast<std::uint32_t>(i));
  }
  return {{"positions", base64_encode(positions.data(), positions.size() * sizeof(float))},
          {"indices", base64_encode(indices.data(), indices.size() * sizeof(std::uint32_t))}};
}

#if OPAPACK_HAVE_VIEWER
// JSON inside a <script> element: "</" would end the element early.
std::string script_safe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) text.replace(at, 2, "<\\/");
  return text;
}
#endif

}  // namespace

nlohmann::json viewer_scene(const PackedScene& scene, const nlohmann::json& metrics, const std::string& method,
                            const std::string& title) {
  nlohmann::json meshes = nlohmann::json::array(), objects = nlohmann::json::array(), pairs = nlohmann::json::array();
  for (const auto* mesh : scene.meshes) meshes.push_back(mesh_json(*mesh));
  for (const auto& o : scene.objects) {
    objects.push_back({{"id", o.id},
                       {"name", o.name},
                       {"mesh", o.mesh},
                       {"properties", o.properties},
                       {"weight_kg", o.weight_kg},
                       {"load_kg", o.load_kg},
                       {"inside", o.inside},
                       {"planned_pose", packing::pose_json(o.planned_pose)},
                       {"settled_pose", o.settled_pose ? packing::pose_json(*o.settled_pose) : nlohmann::json(nullptr)}});
  }
  for (const auto& pair : scene.close_avoidance_pairs) pairs.push_back({pair.a, pair.b, pair.distance_m});
  return {{"format", "opapack-viewer-scene"},
          {"version", 1},
          {"title", title},
          {"method", method},
          {"container", {{"size_m", scene.container_m}, {"box_offsets_x_m", scene.box_offsets_x_m}}},
          {"meshes", meshes},
          {"objects", objects},
          {"close_pairs", pairs},
          {"metrics", metrics}};
}

bool viewer_available() { return OPAPACK_HAVE_VIEWER != 0; }

#if OPAPACK_HAVE_VIEWER
std::string viewer_html(const nlohmann::json& scene) {
  // Cut the template at its two markers first, so text inside the scene is never taken for one.
  const std::string page = detail::kViewerTemplate;
  const std::string scene_marker = "/*OPAPACK_SCENE*/", bundle_marker = "/*OPAPACK_BUNDLE*/";
  const auto scene_at = page.find(scene_marker), bundle_at = page.find(bundle_marker);
  if (scene_at == std::string::npos || bundle_at == std::string::npos || bundle_at < scene_at) {
    throw_internal("the viewer template lacks its scene or bundle marker");
  }
  const std::string bundle = detail::kViewerBundle;
  return page.substr(0, scene_at) +
         script_safe(scene.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)) +
         page.substr(scene_at + scene_marker.size(), bundle_at - scene_at - scene_marker.size()) + bundle +
         page.substr(bundle_at + bundle_marker.size());
}
#else
std::string viewer_html(const nlohmann::json&) {
  throw_usage("this opapack was built with -DOPAPACK_BUILD_VIEWER=OFF and has no viewer page; write --gltf or --png instead");
}
#endif

void write_viewer_html(const nlohmann::json& scene, const std::filesystem::path& path) {
  write_text_file_atomic(path, viewer_html(scene));
}

}  // namespace opapack::viz

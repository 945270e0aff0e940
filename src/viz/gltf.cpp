#include "opapack/viz/gltf.hpp"

#include <cmath>
#include <cstring>

#include <tiny_gltf.h>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/version.hpp"

namespace opapack::viz {
namespace {

tinygltf::Value to_value(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::boolean: return tinygltf::Value(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: return tinygltf::Value(j.get<int>());
    case nlohmann::json::value_t::number_float: return tinygltf::Value(j.get<double>());
    case nlohmann::json::value_t::string: return tinygltf::Value(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      tinygltf::Value::Array a;
      for (const auto& e : j) a.push_back(to_value(e));
      return tinygltf::Value(std::move(a));
    }
    case nlohmann::json::value_t::object: {
      tinygltf::Value::Object o;
      for (const auto& [k, v] : j.items()) o[k] = to_value(v);
      return tinygltf::Value(std::move(o));
    }
    default: return {};  // null
  }
}

// Appends raw data as a buffer view (4-byte aligned, as accessors of floats and uint32 need).
int add_view(tinygltf::Model& gltf, const void* data, std::size_t bytes, int target) {
  auto& buffer = gltf.buffers[0].data;
  while (buffer.size() % 4 != 0) buffer.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = bytes;
  view.target = target;
  const auto* begin = static_cast<const unsigned char*>(data);
  buffer.insert(buffer.end(), begin, begin + bytes);
  gltf.bufferViews.push_back(view);
  return static_cast<int>(gltf.bufferViews.size() - 1);
}

int add_accessor(tinygltf::Model& gltf, int view, int component, int type, std::size_t count, std::vector<double> min = {},
                 std::vector<double> max = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  gltf.accessors.push_back(a);
  return static_cast<int>(gltf.accessors.size() - 1);
}

// A mesh from positions (x, y, z floats) and indices; glTF requires POSITION's bounds.
int add_mesh(tinygltf::Model& gltf, const std::string& name, const std::vector<float>& positions,
             const std::vector<std::uint32_t>& indices, int material, int mode) {
  std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], static_cast<double>(positions[i]));
    hi[i % 3] = std::max(hi[i % 3], static_cast<double>(positions[i]));
  }
  const int position_view = add_view(gltf, positions.data(), positions.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
  const int index_view = add_view(gltf, indices.data(), indices.size() * sizeof(std::uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  tinygltf::Primitive primitive;
  primitive.attributes["POSITION"] =
      add_accessor(gltf, position_view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, positions.size() / 3, lo, hi);
  primitive.indices = add_accessor(gltf, index_view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, indices.size());
  primitive.material = material;
  primitive.mode = mode;
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(primitive);
  gltf.meshes.push_back(mesh);
  return static_cast<int>(gltf.meshes.size() - 1);
}

int add_material(tinygltf::Model& gltf, const std::string& name, unsigned colour) {
  tinygltf::Material m;
  m.name = name;
  m.pbrMetallicRoughness.baseColorFactor = {((colour >> 16) & 255u) / 255.0, ((colour >> 8) & 255u) / 255.0,
                                            (colour & 255u) / 255.0, 1.0};
  m.pbrMetallicRoughness.metallicFactor = 0.0;
  m.pbrMetallicRoughness.roughnessFactor = 0.8;
  gltf.materials.push_back(m);
  return static_cast<int>(gltf.materials.size() - 1);
}

std::vector<double> column_major(const Eigen::Isometry3d& pose) {
  std::vector<double> m(16);
  const Eigen::Matrix4d matrix = pose.matrix();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) m[static_cast<std::size_t>(c * 4 + r)] = matrix(r, c);
  }
  return m;
}

// Writes binary glTF by core's output rules (write_file_atomic).
void write_model(tinygltf::Model& gltf, const std::filesystem::path& path) {
  write_file_atomic(path, [&](const std::filesystem::path& temporary) {
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToFile(&gltf, temporary.string(), true, true, false, true)) {
      throw_output(path.string(), "cannot write the glTF file");
    }
  });
}

}  // namespace

void write_glb(const PackedScene& scene, const std::string& method, const nlohmann::json& metrics,
               const std::filesystem::path& path) {
  tinygltf::Model gltf;
  gltf.asset.version = "2.0";
  gltf.asset.generator = std::string("opapack ") + version();
  gltf.buffers.emplace_back();

  tinygltf::Node root;
  root.name = "container";
  const double half = std::sqrt(0.5);
  root.rotation = {-half, 0.0, 0.0, half};  // x, y, z, w: z-up -> y-up

  const auto [W, L, H] = scene.container_m;
  std::vector<float> corners;
  std::vector<std::uint32_t> edges;
  for (const double x0 : scene.box_offsets_x_m) {  // one box, or several side by side
    const auto base = static_cast<std::uint32_t>(corners.size() / 3);
    for (int i = 0; i < 8; ++i) {
      corners.insert(corners.end(), {static_cast<float>(x0 + ((i & 1) ? W : 0.0)), static_cast<float>((i & 2) ? L : 0.0),
                                     static_cast<float>((i & 4) ? H : 0.0)});
    }
    for (std::uint32_t i = 0; i < 8; ++i) {
      for (std::uint32_t bit : {1u, 2u, 4u}) {
        if ((i & bit) == 0) edges.insert(edges.end(), {base + i, base + (i | bit)});
      }
    }
  }
  tinygltf::Node edge_node;
  edge_node.name = "container_edges";
  edge_node.mesh = add_mesh(gltf, "container_edges", corners, edges, add_material(gltf, "container", 0x333333), TINYGLTF_MODE_LINE);
  gltf.nodes.push_back(edge_node);
  root.children.push_back(0);

  std::vector<int> mesh_of(scene.meshes.size(), -1);
  std::map<unsigned, int> material_of;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    if (mesh_of[o.mesh] < 0) {
      const unsigned colour = property_colour(o.properties);
      auto [material, added] = material_of.try_emplace(colour, 0);
      if (added) material->second = add_material(gltf, o.properties.empty() ? "no_property" : o.properties.front(), colour);
      const geometry::TriangleMesh& mesh = *scene.meshes[o.mesh];
      std::vector<float> positions;
      for (const auto& v : mesh.vertices) positions.insert(positions.end(), {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())});
      std::vector<std::uint32_t> indices;
      for (const auto& f : mesh.faces) indices.insert(indices.end(), {static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]), static_cast<std::uint32_t>(f[2])});
      mesh_of[o.mesh] = add_mesh(gltf, o.id, positions, indices, material->second, TINYGLTF_MODE_TRIANGLES);
    }
    nlohmann::json close_to = nlohmann::json::array();
    for (const auto& pair : scene.close_avoidance_pairs) {
      if (pair.a == i) close_to.push_back(pair.b);
      if (pair.b == i) close_to.push_back(pair.a);
    }
    tinygltf::Node node;
    node.name = std::to_string(i) + "_" + o.id;
    node.mesh = mesh_of[o.mesh];
    node.matrix = column_major(o.final_pose());
    node.extras = to_value({{"id", o.id},
                            {"name", o.name},
                            {"properties", o.properties},
                            {"weight_kg", o.weight_kg},
                            {"load_kg", o.load_kg},
                            {"inside", o.inside},
                            {"placement", i},
                            {"close_to", close_to}});
    gltf.nodes.push_back(node);
    root.children.push_back(static_cast<int>(gltf.nodes.size() - 1));
  }
  gltf.nodes.push_back(root);
  tinygltf::Scene s;
  s.name = "packing";
  s.nodes.push_back(static_cast<int>(gltf.nodes.size() - 1));
  s.extras = to_value({{"format", "opapack-scene"}, {"method", method}, {"container_m", scene.container_m}, {"box_offsets_x_m", scene.box_offsets_x_m}, {"metrics", metrics}});
  gltf.scenes.push_back(s);
  gltf.defaultScene = 0;

  write_model(gltf, path);
}

void write_mesh_glb(const geometry::TriangleMesh& mesh, const std::filesystem::path& path, const std::string& name) {
  tinygltf::Model gltf;
  gltf.asset.version = "2.0";
  gltf.asset.generator = std::string("opapack ") + version();
  gltf.buffers.emplace_back();
  std::vector<float> positions;
  positions.reserve(mesh.vertices.size() * 3);
  for (const auto& v : mesh.vertices) positions.insert(positions.end(), {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())});
  std::vector<std::uint32_t> indices;
  indices.reserve(mesh.faces.size() * 3);
  for (const auto& f : mesh.faces) {
    for (const int corner : f) indices.push_back(static_cast<std::uint32_t>(corner));
  }
  tinygltf::Node node;
  node.name = name;
  node.mesh = add_mesh(gltf, name, positions, indices, -1, TINYGLTF_MODE_TRIANGLES);
  gltf.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  gltf.scenes.push_back(scene);
  gltf.defaultScene = 0;
  write_model(gltf, path);
}

}  // namespace opapack::viz

#include "opapack/geometry/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/geometry/validation.hpp"

namespace opapack::geometry {
namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];
      out.vertices.emplace_back(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z));
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left after triangulation
      out.faces.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                           base + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], transform, out);
}

}  // namespace

bool is_mesh_file(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const char* const kFormats[] = {".obj", ".stl", ".ply", ".gltf", ".glb"};
  return std::find(std::begin(kFormats), std::end(kFormats), extension) != std::end(kFormats);
}

TriangleMesh load_mesh(const std::filesystem::path& path) {
  const std::string name = path.string();
  if (!std::filesystem::exists(path)) throw_input(name, "mesh file does not exist");
  if (!is_mesh_file(path)) {
    throw_input(name, "unsupported mesh format '" + path.extension().string() + "' (use .obj, .stl, .ply, .gltf or .glb)");
  }
  Assimp::Importer importer;
  // Keep NaN and degenerate input as it is, so validation can name it instead of assimp hiding it.
  const aiScene* scene = importer.ReadFile(name, aiProcess_Triangulate | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string reason = importer.GetErrorString();
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    throw_input(name, "cannot read mesh: " + (reason.empty() ? std::string("unknown assimp error") : reason));
  }
  TriangleMesh mesh;
  collect(scene, scene->mRootNode, aiMatrix4x4(), mesh);
  if (mesh.faces.empty()) throw_input(name, "mesh has no faces");
  check_finite(mesh, name);  // welding needs finite coordinates
  mesh.weld(1e-9);
  return mesh;
}

std::string to_obj_text(const TriangleMesh& mesh) {
  std::ostringstream out;
  char line[128];
  for (const auto& v : mesh.vertices) {
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", v.x(), v.y(), v.z());
    out << line;
  }
  for (const auto& f : mesh.faces) out << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
  return out.str();
}

void save_obj(const TriangleMesh& mesh, const std::filesystem::path& path) {
  write_text_file_atomic(path, to_obj_text(mesh));
}

std::string to_glb_bytes(const TriangleMesh& mesh, const std::string& name) {
  std::string bin;
  auto put = [&bin](const void* data, std::size_t n) { bin.append(static_cast<const char*>(data), n); };
  Aabb box = mesh.bounds();
  for (const auto& v : mesh.vertices) {
    const float p[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
    put(p, sizeof p);
  }
  const std::size_t index_offset = bin.size();
  for (const auto& f : mesh.faces) {
    const std::uint32_t t[3] = {static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]), static_cast<std::uint32_t>(f[2])};
    put(t, sizeof t);
  }
  const nlohmann::json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "opapack"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}, {"name", name}}}},
      {"meshes", {{{"name", name}, {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 4}}}}}}},
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", index_offset}, {"target", 34962}},
                       {{"buffer", 0}, {"byteOffset", index_offset}, {"byteLength", bin.size() - index_offset}, {"target", 34963}}}},
      {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", mesh.vertices.size()}, {"type", "VEC3"},
                      {"min", {static_cast<float>(box.min.x()), static_cast<float>(box.min.y()), static_cast<float>(box.min.z())}},
                      {"max", {static_cast<float>(box.max.x()), static_cast<float>(box.max.y()), static_cast<float>(box.max.z())}}},
                     {{"bufferView", 1}, {"componentType", 5125}, {"count", 3 * mesh.faces.size()}, {"type", "SCALAR"}}}}};
  std::string json = gltf.dump();
  while (json.size() % 4 != 0) json += ' ';  // chunks are 4-byte aligned
  while (bin.size() % 4 != 0) bin += '\0';
  std::string out;
  auto u32 = [&out](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  out += "glTF";
  u32(2);
  u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  u32(static_cast<std::uint32_t>(json.size()));
  out += "JSON";
  out += json;
  u32(static_cast<std::uint32_t>(bin.size()));
  out.append("BIN\0", 4);
  out += bin;
  return out;
}

void save_glb(const TriangleMesh& mesh, const std::filesystem::path& path, const std::string& name) {
  write_text_file_atomic(path, to_glb_bytes(mesh, name));
}

}  // namespace opapack::geometry

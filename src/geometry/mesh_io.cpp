#include "opapack/geometry/mesh_io.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <fmt/format.h>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/text.hpp"
#include "opapack/geometry/validation.hpp"

namespace opapack::geometry {
namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, const std::string& name, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];
      out.vertices.emplace_back(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z));
    }
    // Polygons become triangle fans here rather than in assimp's Triangulate step, which aborts
    // the process on malformed faces (found by fuzzing a truncated PLY). Points and lines are
    // skipped; a face naming a vertex that does not exist is bad input.
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3) continue;
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) {
          throw_input(name, "face " + std::to_string(f) + " names vertex " + std::to_string(face.mIndices[k]) + " of " +
                                std::to_string(mesh->mNumVertices));
        }
      }
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
        out.faces.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[k]),
                             base + static_cast<int>(face.mIndices[k + 1])});
      }
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], transform, name, out);
}

// assimp 5.2 reads a PLY whose header never ends in an endless loop (found by fuzzing): a PLY
// must show its end_header line within the first 64 KiB, as every real one does.
void check_ply_header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("ply", 0) != 0) throw_input(path.string(), "not a PLY file (it does not start with 'ply')");
  const auto end = head.find("end_header");
  if (end == std::string::npos || (end > 0 && head[end - 1] != '\n' && head[end - 1] != '\r')) {
    throw_input(path.string(), "PLY header has no end_header line in its first 64 KiB");
  }
}

}  // namespace

bool is_mesh_file(const std::filesystem::path& path) {
  const std::string extension = ascii_lower(path.extension().string());
  static const char* const kFormats[] = {".obj", ".stl", ".ply", ".gltf", ".glb"};
  return std::find(std::begin(kFormats), std::end(kFormats), extension) != std::end(kFormats);
}

TriangleMesh load_mesh(const std::filesystem::path& path) {
  const std::string name = path.string();
  if (!std::filesystem::exists(path)) throw_input(name, "mesh file does not exist");
  if (!is_mesh_file(path)) {
    throw_input(name, "unsupported mesh format '" + path.extension().string() + "' (use .obj, .stl, .ply, .gltf or .glb)");
  }
  if (ascii_lower(path.extension().string()) == ".ply") check_ply_header(path);
  Assimp::Importer importer;
  // Keep NaN and degenerate input as it is, so validation can name it instead of assimp hiding it.
  const aiScene* scene = importer.ReadFile(name, 0);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string reason = importer.GetErrorString();
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    throw_input(name, "cannot read mesh: " + (reason.empty() ? std::string("unknown assimp error") : reason));
  }
  TriangleMesh mesh;
  collect(scene, scene->mRootNode, aiMatrix4x4(), name, mesh);
  if (mesh.faces.empty()) throw_input(name, "mesh has no faces");
  check_finite(mesh, name);  // welding needs finite coordinates
  mesh.weld(1e-9);
  return mesh;
}

std::string to_obj_text(const TriangleMesh& mesh) {
  std::ostringstream out;
  for (const auto& v : mesh.vertices) out << fmt::format("v {:.9g} {:.9g} {:.9g}\n", v.x(), v.y(), v.z());
  for (const auto& f : mesh.faces) out << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
  return out.str();
}

void save_obj(const TriangleMesh& mesh, const std::filesystem::path& path) {
  write_text_file_atomic(path, to_obj_text(mesh));
}

}  // namespace opapack::geometry

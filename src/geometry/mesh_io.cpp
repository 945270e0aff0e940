#include "opapack/geometry/mesh_io.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <fmt/format.h>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/text.hpp"
#include "opapack/geometry/validation.hpp"

namespace opapack::geometry {
namespace {

constexpr std::size_t kPlyHeaderLimit = 64 * 1024;  // a PLY header must end within this many bytes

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

// assimp 5.2 loops forever on some malformed PLY headers (found by fuzzing: a header that never
// ends, and an end_header followed by a control byte instead of a line break). So the header is
// checked against the PLY grammar first, line by line, within the first 64 KiB as every real one is.
bool is_ply_scalar_type(const std::string& type) {
  static const char* const kTypes[] = {"char",  "uchar", "short", "ushort",  "int",     "uint",   "float",  "double", "int8",
                                       "uint8", "int16", "uint16", "int32",  "uint32",  "float32", "float64"};
  return std::find(std::begin(kTypes), std::end(kTypes), type) != std::end(kTypes);
}

// `head`: the first 64 KiB of the file (or all of it when shorter); `name` for messages.
void check_ply_header(const std::string& head, const std::string& name) {
  if (head.rfind("ply", 0) != 0) throw_input(name, "not a PLY file (it does not start with 'ply')");
  bool seen_format = false, seen_element = false;
  std::size_t begin = 0;
  for (int line_number = 1;; ++line_number) {
    const auto newline = head.find('\n', begin);
    if (newline == std::string::npos) throw_input(name, "PLY header has no end_header line in its first 64 KiB");
    std::string line = head.substr(begin, newline - begin);
    begin = newline + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto bad_line = [&](const std::string& why) {
      throw_input(name, fmt::format("PLY header line {} {}", line_number, why));
    };
    for (const char c : line) {
      if ((c < ' ' && c != '\t') || c > '~') bad_line(fmt::format("holds the control or non-ASCII byte 0x{:02x}", static_cast<unsigned char>(c)));
    }
    std::istringstream words(line);
    std::vector<std::string> word{std::istream_iterator<std::string>(words), std::istream_iterator<std::string>()};
    if (line_number == 1) {
      if (word.size() != 1 || word[0] != "ply") bad_line("is '" + line + "', not 'ply'");
      continue;
    }
    if (word.empty()) bad_line("is empty");
    const std::string& keyword = word[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (word.size() != 1) bad_line("has words after end_header");
      if (!seen_format) throw_input(name, "PLY header has no format line");
      return;
    }
    if (keyword == "format") {
      if (word.size() != 3 || (word[1] != "ascii" && word[1] != "binary_little_endian" && word[1] != "binary_big_endian")) {
        bad_line("'" + line + "' is not 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      }
      seen_format = true;
    } else if (keyword == "element") {
      if (word.size() != 3 || word[2].find_first_not_of("0123456789") != std::string::npos || word[2].size() > 12) {
        bad_line("'" + line + "' is not 'element <name> <count>'");
      }
      seen_element = true;
    } else if (keyword == "property") {
      if (!seen_element) bad_line("has a property before any element");
      const bool scalar = word.size() == 3 && is_ply_scalar_type(word[1]);
      const bool list = word.size() == 5 && word[1] == "list" && is_ply_scalar_type(word[2]) && is_ply_scalar_type(word[3]);
      if (!scalar && !list) bad_line("'" + line + "' is not 'property <type> <name>' or 'property list <type> <type> <name>'");
    } else {
      bad_line("starts with the unknown keyword '" + keyword + "'");
    }
  }
}

TriangleMesh mesh_of_scene(const Assimp::Importer& importer, const aiScene* scene, const std::string& name) {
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
  if (ascii_lower(path.extension().string()) == ".ply") {
    std::ifstream in(path, std::ios::binary);
    std::string head(kPlyHeaderLimit, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    check_ply_header(head, name);
  }
  Assimp::Importer importer;
  // Keep NaN and degenerate input as it is, so validation can name it instead of assimp hiding it.
  return mesh_of_scene(importer, importer.ReadFile(name, 0), name);
}

TriangleMesh load_mesh_from_memory(const std::string& bytes, const std::string& format, const std::string& source) {
  static const char* const kFormats[] = {"obj", "stl", "ply", "glb"};
  if (std::find(std::begin(kFormats), std::end(kFormats), format) == std::end(kFormats)) {
    throw_input(source, "unsupported mesh format '" + format + "' (use obj, stl, ply or glb)");
  }
  if (bytes.empty()) throw_input(source, "mesh is empty");
  if (format == "ply") check_ply_header(bytes.substr(0, kPlyHeaderLimit), source);
  Assimp::Importer importer;
  return mesh_of_scene(importer, importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, format.c_str()), source);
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

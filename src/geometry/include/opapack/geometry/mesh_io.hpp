#pragma once
/// @file
/// Reading and writing mesh files. Coordinates are taken as metres, unchanged.

#include <filesystem>
#include <string>

#include "opapack/geometry/mesh.hpp"

namespace opapack::geometry {

/// Whether the file's extension is one load_mesh() reads (.obj, .stl, .ply, .gltf, .glb, any case).
bool is_mesh_file(const std::filesystem::path& path);

/// Reads an OBJ, STL, PLY, glTF or GLB file (through assimp), triangulated, with all of its
/// sub-meshes merged and coincident vertices welded. It does not validate: see validate_mesh().
/// @throws Error(kInput) naming the file when it is missing, of an unknown format, unreadable,
/// or holds no triangles.
TriangleMesh load_mesh(const std::filesystem::path& path);

/// load_mesh() for a file's bytes held in memory (a mesh sent over the network): `format` is
/// "obj", "stl", "ply" or "glb" (glTF's text form names outside buffers, so it is not taken).
/// @throws Error(kInput) naming `source` for an unknown format, empty or unreadable bytes, or
/// a mesh with no triangles.
TriangleMesh load_mesh_from_memory(const std::string& bytes, const std::string& format, const std::string& source);

/// Writes a Wavefront OBJ (v and f lines only), atomically. @throws Error(kOutput).
void save_obj(const TriangleMesh& mesh, const std::filesystem::path& path);
/// The OBJ text save_obj() writes.
std::string to_obj_text(const TriangleMesh& mesh);

// Binary glTF is written by one writer, tinygltf's, in viz (viz::write_mesh_glb).

}  // namespace opapack::geometry

// Mesh loading (assimp) and validation: the first byte picks OBJ, PLY or STL.
#include "fuzz_support.hpp"
#include "opapack/core/error.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/geometry/validation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kNames[] = {"mesh.obj", "mesh.ply", "mesh.stl"};
  const auto file = opapack::fuzz::write_input(data + 1, size - 1, kNames[data[0] % 3]);
  try {
    const auto mesh = opapack::geometry::load_mesh(file);
    (void)opapack::geometry::validate_mesh(mesh, file.string());
  } catch (const opapack::Error&) {
  }
  return 0;
}

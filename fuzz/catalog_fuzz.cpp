// Catalog files: the first byte picks JSON or CSV, the rest is the file. A box mesh lies beside
// it, so that inputs naming "box.obj" get past the mesh and into the object checks.
#include "fuzz_support.hpp"
#include "opapack/catalog/catalog_io.hpp"
#include "opapack/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char kBox[] =
      "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nv 0 0 0.1\nv 0.1 0 0.1\nv 0.1 0.1 0.1\nv 0 0.1 0.1\n"
      "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  opapack::fuzz::write_input(reinterpret_cast<const std::uint8_t*>(kBox), sizeof kBox - 1, "box.obj");
  const bool json = (data[0] & 1) == 0;
  const auto file = opapack::fuzz::write_input(data + 1, size - 1, json ? "catalog.json" : "catalog.csv");
  try {
    (void)opapack::catalog::load_catalog_file(file);
  } catch (const opapack::Error&) {
  }
  return 0;
}

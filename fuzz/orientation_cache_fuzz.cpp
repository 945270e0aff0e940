// The orientation cache file, through the public orientations_for. The input is the file's body
// after its header: the header holds this build's version and commit, which no stored seed could
// match from one commit to the next, so the target writes it (the layout of save() in
// catalog/orientation_cache.cpp). Whatever the file holds, the orientations returned must be
// ones a packer can use: finite, of a pose the object has, at the cell size asked for.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "opapack/catalog/orientation_cache.hpp"
#include "opapack/catalog/shapes.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/version.hpp"

namespace {

constexpr double kCellM = 0.01;

const opapack::catalog::Catalog& one_box() {
  static const opapack::catalog::Catalog catalog = [] {
    opapack::catalog::CatalogObject box;
    box.id = box.name = "box";
    box.category = "box";
    box.subset = "kitchen";
    box.source = "fuzz";
    box.convex_parts.push_back(opapack::catalog::shapes::box(0.05, 0.03, 0.02));
    box.mesh = box.convex_parts.front();
    box.decomposition = opapack::catalog::Decomposition::kConstructed;
    opapack::catalog::finalize_object(box);
    opapack::catalog::Catalog c;
    c.add(std::move(box));
    return c;
  }();
  return catalog;
}

std::string cache_header() {
  const std::string stamp = std::string(opapack::version()) + " " + opapack::git_commit();
  const auto length = static_cast<std::uint32_t>(stamp.size());
  return "opapack-orientations-1\n" + std::string(reinterpret_cast<const char*>(&length), sizeof length) + stamp;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string header = cache_header();
  std::string file = header + opapack::fuzz::as_text(data, size);
  const auto path = opapack::fuzz::write_input(reinterpret_cast<const std::uint8_t*>(file.data()), file.size(), "orientations-10000um.bin");
  const auto& catalog = one_box();
  const auto orientations = opapack::catalog::orientations_for(catalog, {0}, kCellM, 1, path.parent_path());
  for (const auto& o : orientations.at(0)) {
    const bool usable = o.rotation.allFinite() && o.translation.allFinite() && o.pose >= 0 &&
                        static_cast<std::size_t>(o.pose) < catalog.objects()[0].poses.size() && o.maps.cell_m == kCellM &&
                        std::isfinite(o.maps.height_m) && o.maps.bottom.size() == static_cast<std::size_t>(o.maps.nx) * o.maps.ny &&
                        o.maps.top.size() == o.maps.bottom.size();
    if (!usable) std::abort();
  }
  return 0;
}

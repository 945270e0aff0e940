#include "opapack/catalog/object.hpp"

#include "opapack/catalog/decomposition.hpp"
#include "opapack/core/error.hpp"
#include "opapack/geometry/validation.hpp"

namespace opapack::catalog {

void check_object_id(const std::string& id, const std::string& where) {
  const auto fail = [&](const std::string& why) { throw_input(where, "object id '" + id + "' " + why); };
  if (id.empty()) fail("is empty");
  if (id.size() > kMaxIdLength) fail("is longer than " + std::to_string(kMaxIdLength) + " characters");
  const auto alnum = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); };
  if (!alnum(id.front())) fail("must start with a letter or a digit");
  for (const char c : id) {
    if (!alnum(c) && c != '_' && c != '-' && c != '.') {
      fail("holds '" + std::string(1, c) + "'; ids may hold only letters, digits, '_', '-' and '.'");
    }
  }
}

std::vector<std::string> paper_subsets() { return {std::begin(kSubsets), std::begin(kSubsets) + kPaperSubsetCount}; }

bool is_paper_subset(const std::string& subset) {
  for (std::size_t i = 0; i < kPaperSubsetCount; ++i) {
    if (subset == kSubsets[i]) return true;
  }
  return false;
}

const char* to_string(Decomposition d) {
  switch (d) {
    case Decomposition::kConstructed: return "constructed";
    case Decomposition::kProvided: return "provided";
    case Decomposition::kHacd: return "hacd";
    case Decomposition::kSingleHull: return "single_hull";
  }
  return "unknown";
}

std::optional<Decomposition> decomposition_from_string(const std::string& s) {
  for (auto d : {Decomposition::kConstructed, Decomposition::kProvided, Decomposition::kHacd, Decomposition::kSingleHull}) {
    if (s == to_string(d)) return d;
  }
  return std::nullopt;
}

std::vector<const geometry::TriangleMesh*> CatalogObject::solid_surfaces() const {
  std::vector<const geometry::TriangleMesh*> out;
  if (watertight) {
    out.push_back(&mesh);
  } else {
    for (const auto& part : convex_parts) out.push_back(&part);
  }
  return out;
}

std::vector<geometry::Orientation> CatalogObject::orientations(double cell_m) const {
  return geometry::build_orientations(poses, solid_surfaces(), cell_m);
}

void finalize_object(CatalogObject& object) {
  const std::string source = object.source.empty() ? object.id : object.source;
  properties::validate(object.properties, source);
  const geometry::MeshReport report = geometry::validate_mesh(object.mesh, source);
  object.watertight = report.watertight();
  object.warnings = report.warnings;
  if (object.convex_parts.empty()) {
    DecompositionResult parts = decompose(object.mesh, source);
    object.convex_parts = std::move(parts.parts);
    object.decomposition = parts.method;
    for (const auto& note : parts.notes) object.warnings.push_back(source + ": " + note);
  }
  object.hull = geometry::convex_hull(object.mesh.vertices, source);
  if (object.watertight) {
    object.mass = geometry::surface_mass_properties(object.mesh);
  } else {
    object.mass = geometry::voxelised_mass_properties(object.convex_parts);
  }
  if (!(object.mass.volume_m3 > 0)) throw_input(source, "object has no volume");
  // More candidates than the 4 that are used: poses whose maps repeat an earlier pose's (the
  // opposite faces of a box) do not take one of the 4 places.
  object.poses = geometry::stable_poses(object.hull, object.mass.center_of_mass_m, kCandidatePoses);
  if (object.poses.empty()) throw_input(source, "no planar-stable pose (centre of mass outside the convex hull)");
  object.weight_kg = properties::weight_kg(object.mass.volume_m3, object.properties.density_level);
}

}  // namespace opapack::catalog

#pragma once
/// @file
/// A catalog object: its mesh, convex parts, mass properties, resting poses and properties.
/// Objects are built once and then read-only (the constant model).

#include <optional>
#include <string>
#include <vector>

#include "opapack/geometry/hull.hpp"
#include "opapack/geometry/mass.hpp"
#include "opapack/geometry/mesh.hpp"
#include "opapack/geometry/orientations.hpp"
#include "opapack/geometry/stable_poses.hpp"
#include "opapack/properties/properties.hpp"

namespace opapack::catalog {

/// Where an object's convex parts come from.
enum class Decomposition {
  kConstructed,  ///< built as a union of convex pieces: exact by construction
  kProvided,     ///< given with the mesh (catalog file or dataset), each taken as its convex hull
  kHacd,         ///< computed by Bullet's HACD on import
  kSingleHull,   ///< the mesh's single convex hull: the honest last resort
};
const char* to_string(Decomposition d);
std::optional<Decomposition> decomposition_from_string(const std::string& s);

/// The subsets opapack knows, kept here only: the three the paper names (the first
/// kPaperSubsetCount; "all" is their union), then `ycb` for imported real scans. Imported
/// objects may also form subsets of their own, named like ids.
inline constexpr const char* kSubsets[] = {"kitchen", "hardware_stationery", "daily_necessities", "ycb"};
inline constexpr std::size_t kPaperSubsetCount = 3;
/// The paper's subsets, in kSubsets order.
std::vector<std::string> paper_subsets();
/// Whether `subset` is one of the paper's (a member of "all").
bool is_paper_subset(const std::string& subset);

/// Object ids name files and folders (a catalog's mesh folders), so they are restricted to a
/// portable set: 1 to 128 characters from A-Z, a-z, 0-9, '_', '-' and '.', starting with a
/// letter or digit. No separators, no "..", nothing a shell or a file system reads specially.
inline constexpr std::size_t kMaxIdLength = 128;
/// @throws Error(kInput) "<where>: object id '<id>' ..." naming the rule it breaks.
void check_object_id(const std::string& id, const std::string& where);

/// Resting poses kept per object; orientations use the 4 most probable distinct ones.
inline constexpr int kCandidatePoses = 12;

struct CatalogObject {
  std::string id;        ///< unique, stable: used on the command line and in reports
  std::string name;      ///< human-readable ("ceramic mug")
  std::string category;  ///< "mug", "hammer", ...
  std::string subset;    ///< one of kSubsets, or an imported subset's own name
  std::string source;    ///< the mesh file it came from, or "builtin"
  properties::Properties properties;

  geometry::TriangleMesh mesh;                      ///< object frame, metres
  std::vector<geometry::TriangleMesh> convex_parts; ///< convex solids covering the object, object frame
  Decomposition decomposition = Decomposition::kConstructed;

  bool watertight = false;               ///< mesh closed and consistently oriented
  std::vector<std::string> warnings;     ///< validation warnings, one line each
  geometry::MassProperties mass;         ///< volume and centre of mass (method records the fallback)
  geometry::ConvexHull hull;             ///< hull of the whole mesh
  std::vector<geometry::StablePose> poses;  ///< candidate resting poses, most probable first (at most kCandidatePoses)
  double weight_kg = 0;                  ///< volume x mean density of the density level
  std::optional<double> measured_mass_kg;  ///< a dataset's real mass, when it has one

  /// The closed surfaces that bound the solid: the mesh when watertight, else the convex parts.
  std::vector<const geometry::TriangleMesh*> solid_surfaces() const;
  /// Orientations with conservative maps at `cell_m`: the 4 most probable poses that add maps
  /// no earlier pose had, 8 yaws each, duplicates merged (see geometry::build_orientations).
  std::vector<geometry::Orientation> orientations(double cell_m) const;
};

/// Completes an object whose id, name, category, subset, properties, mesh and (optionally)
/// convex parts are set: validates the mesh, decomposes it when it has no parts, computes mass
/// properties (surface when watertight, else the voxelised parts), the hull, the stable poses
/// and the weight.
/// @throws Error(kInput) naming `source` for an invalid mesh or properties, or an object with
/// no stable pose.
void finalize_object(CatalogObject& object);

}  // namespace opapack::catalog

#pragma once
/// @file
/// A catalog: a list of finished objects, looked up by id and by subset.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "opapack/catalog/object.hpp"

namespace opapack::catalog {

class Catalog {
 public:
  /// Adds a finished object (see finalize_object).
  /// @throws Error(kInput) when its id breaks check_object_id, is taken, or differs from a
  ///         taken one only in case.
  void add(CatalogObject object);
  /// Appends every object of another catalog. @throws Error(kInput) on a repeated id.
  void merge(Catalog other);

  const std::vector<CatalogObject>& objects() const { return objects_; }
  std::size_t size() const { return objects_.size(); }
  /// Object by id, or nullptr.
  const CatalogObject* find(const std::string& id) const;
  /// @throws Error(kUsage) "unknown object id 'X'".
  const CatalogObject& at(const std::string& id) const;
  /// Indices of the objects in a subset; "all" means the paper's three subsets (kitchen,
  /// hardware_stationery, daily_necessities), not imported ones.
  /// @throws Error(kUsage) naming the subset and the known ones when it is empty or unknown.
  std::vector<std::size_t> subset_indices(const std::string& subset) const;
  /// Subset names present, sorted, with their object counts.
  std::map<std::string, std::size_t> subset_counts() const;

 private:
  std::vector<CatalogObject> objects_;
  std::map<std::string, std::size_t> by_id_;
  std::map<std::string, std::size_t> by_folded_id_;  ///< ids in lower case
};

/// The built-in generated catalog (see generator.hpp): over 1,000 objects, exact convex parts.
Catalog builtin_catalog();

/// Where imported catalogs live: $OPAPACK_HOME, else $XDG_DATA_HOME/opapack, else
/// ~/.local/share/opapack. Imports default to <home>/catalogs/<subset>.json.
std::filesystem::path data_home();

/// Refuses an import whose ids are already taken where the import will be loaded beside them:
/// by the built-in set, and, when `destination` is in <data_home>/catalogs, by the other
/// catalog files there (`destination` itself is what the import replaces).
/// @throws Error(kInput) naming the id and the catalog that has it.
void check_import_ids(const Catalog& imported, const std::filesystem::path& destination);

/// The built-in set plus every catalog file in <data_home>/catalogs, plus `extra` files.
/// @throws Error(kInput) naming the file for any unreadable catalog.
Catalog load_default_catalog(const std::vector<std::filesystem::path>& extra = {});

}  // namespace opapack::catalog

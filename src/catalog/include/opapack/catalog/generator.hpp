#pragma once
/// @file
/// The generated built-in catalog: over 1,000 everyday objects in the paper's three subsets
/// (kitchen, hardware_stationery, daily_necessities), from parametric shape families with
/// realistic sizes, each a union of non-overlapping convex pieces (an exact decomposition),
/// labelled by the property guide. Deterministic: the same generator version and seed give the
/// same objects, to the byte.

#include <cstdint>
#include <string>
#include <vector>

#include "opapack/catalog/catalog.hpp"

namespace opapack::catalog {

/// Bumped whenever the generator's output changes; part of the cache key.
inline constexpr int kGeneratorVersion = 1;
inline constexpr std::uint64_t kGeneratorSeed = 1032;

/// One category of the generator, for documentation and tests.
struct CategoryInfo {
  std::string category;
  std::string subset;
  int count = 0;
};
/// Every category with its subset and the number of instances generated.
std::vector<CategoryInfo> generator_categories();

/// Generates the catalog objects (finished: validated, with mass, hull and stable poses), using
/// `workers` threads (0: one per core). The output does not depend on the thread count.
std::vector<CatalogObject> generate_objects(std::size_t workers = 0);

}  // namespace opapack::catalog

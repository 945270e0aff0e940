#pragma once
/// @file
/// Orientations with heightmaps for many objects, computed in parallel and cached on disk.
///
/// The cache file `<cache_dir>/orientations-<cell in um>.bin` holds, per object, a fingerprint
/// of everything the maps depend on (the object's id, surfaces and resting poses) and its
/// orientations. It is tied to the opapack version and commit that wrote it: any other build
/// ignores and rewrites it, so a change to the rasteriser can never serve stale maps.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "opapack/catalog/catalog.hpp"

namespace opapack::catalog {

/// A 64-bit hash of the object's id, its solid surfaces and its stable poses.
std::uint64_t orientation_fingerprint(const CatalogObject& object);

struct OrientationCacheStats {
  std::size_t reused = 0;    ///< objects whose orientations came from the cache
  std::size_t computed = 0;  ///< objects rasterised now
};

/// Orientations at `cell_m` for the objects at `indices`, in that order, on `workers` threads
/// (0: one per core). With an empty `cache_dir` nothing is read or written. A cache that cannot
/// be read is ignored; one that cannot be written is skipped (the result is the same).
std::vector<std::vector<geometry::Orientation>> orientations_for(const Catalog& catalog,
                                                                 const std::vector<std::size_t>& indices,
                                                                 double cell_m, std::size_t workers,
                                                                 const std::filesystem::path& cache_dir,
                                                                 OrientationCacheStats* stats = nullptr);

}  // namespace opapack::catalog

#pragma once
/// @file
/// The constant packing model: the container and, for every object that can appear, its
/// orientations with heightmaps at the container's cell size and its convex part shapes.
/// Built once, then shared read-only by every episode and thread.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "opapack/catalog/catalog.hpp"
#include "opapack/geometry/distance.hpp"
#include "opapack/packing/container.hpp"
#include "opapack/packing/rules.hpp"

namespace opapack::packing {

/// Upper bound on merged orientations per object: 4 poses x 8 yaws.
inline constexpr int kMaxOrientations = 32;

/// A covered cell of an orientation's footprint, for loops that skip empty cells.
struct FootprintCell {
  int i = 0, j = 0;   ///< cell within the footprint
  float bottom = 0;   ///< metres above the object's lowest point
  float top = 0;
};

/// A covered cell as the offset loops read it: its index in the container grid relative to the
/// offset's own cell (i * grid_ny + j) and its bottom negated (h + -bottom is h - bottom to the bit).
struct GridCell {
  std::int32_t offset = 0;
  float negated_bottom = 0;
};

/// An orientation's covered cells, row by row (increasing i, then j).
struct FootprintCells {
  std::vector<FootprintCell> cells;
  std::vector<GridCell> grid_cells;  ///< cells[k] in the container grid, for rows of grid_ny cells
  /// Footprint row i's cells are cells[row_start[i]] to cells[row_start[i + 1] - 1]; nx + 1 entries.
  std::vector<int> row_start;
  float sum_top = 0;   ///< sum of top over the covered cells, metres
  int nx = 0, ny = 0;  ///< the footprint's extent, cells: every covered cell has i < nx and j < ny
  int grid_ny = 0;     ///< the container grid's row length that grid_cells index
};

/// The covered cells of `maps` (those it covers), with their bottoms and tops, indexed for a
/// container grid of rows of `grid_ny` cells.
FootprintCells footprint_cells(const geometry::HeightMaps& maps, int grid_ny);

struct ObjectModel {
  std::size_t catalog_index = 0;
  const catalog::CatalogObject* object = nullptr;
  std::vector<geometry::Orientation> orientations;  ///< maps at the container's cell size
  std::vector<FootprintCells> footprints;           ///< per orientation
  std::vector<geometry::ConvexShape> part_shapes;   ///< convex parts, object frame, for distances
  double volume_m3 = 0;
  double weight_kg = 0;
};

class PackingModel {
 public:
  /// Builds the model for the objects at `catalog_indices` (all objects when empty), using
  /// `workers` threads (0: one per core). With a `cache_dir`, orientation maps are read from and
  /// written to the cache there (see catalog/orientation_cache.hpp). `rules` decide which
  /// objects must be kept apart and which carry no or a limited load. Keeps a reference to
  /// `catalog`, which must outlive it.
  /// @throws Error(kUsage) for an invalid container.
  PackingModel(const catalog::Catalog& catalog, const ContainerConfig& config,
               const std::vector<std::size_t>& catalog_indices = {}, std::size_t workers = 0,
               const std::filesystem::path& cache_dir = {}, PackingRules rules = default_rules());

  const ContainerConfig& config() const { return config_; }
  const catalog::Catalog& catalog() const { return *catalog_; }
  /// @throws Error(kInternal) for an index the model was not built for.
  const ObjectModel& object(std::size_t catalog_index) const;
  bool has(std::size_t catalog_index) const;
  /// Catalog indices the model holds, in increasing order.
  const std::vector<std::size_t>& indices() const { return indices_; }

  const PackingRules& rules() const { return rules_; }
  /// Bit r set when rule r of rules().avoid relates catalog objects a and b; symmetric. Two
  /// placements of one catalog object relate when the object matches both sides of a rule.
  std::uint32_t avoidance_mask(std::size_t a, std::size_t b) const {
    return avoid_[static_cast<std::size_t>(slot_[a]) * indices_.size() + static_cast<std::size_t>(slot_[b])];
  }
  bool must_avoid(std::size_t a, std::size_t b) const { return avoidance_mask(a, b) != 0; }
  /// Whether catalog object a must be kept apart from some object of the model.
  bool has_partners(std::size_t a) const { return has_partners_[static_cast<std::size_t>(slot_[a])] != 0; }
  /// Whether nothing may rest on catalog object a (rules().nothing_on_top_of).
  bool carries_nothing(std::size_t a) const { return carries_nothing_[static_cast<std::size_t>(slot_[a])] != 0; }

 private:
  ContainerConfig config_;
  const catalog::Catalog* catalog_;
  std::vector<std::size_t> indices_;
  std::vector<int> slot_;  ///< catalog index -> position in objects_, or -1
  std::vector<ObjectModel> objects_;
  PackingRules rules_;
  std::vector<std::uint32_t> avoid_;  ///< [slot a * objects + slot b]
  std::vector<char> has_partners_, carries_nothing_;  ///< per slot
};

}  // namespace opapack::packing

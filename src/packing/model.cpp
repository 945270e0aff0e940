#include "opapack/packing/model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>

#include "opapack/catalog/orientation_cache.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/parallel.hpp"

namespace opapack::packing {
namespace {

void check_size(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0) {
    throw_usage("container " + std::string(field) + " " + std::to_string(value) + " m must be a positive number");
  }
}

}  // namespace

int ContainerConfig::nx() const { return static_cast<int>(std::lround(width_m / cell_m)); }
int ContainerConfig::ny() const { return static_cast<int>(std::lround(length_m / cell_m)); }

void ContainerConfig::validate() const {
  check_size("width", width_m);
  check_size("length", length_m);
  check_size("height", height_m);
  check_size("cell size", cell_m);
  if (z_step_m < 0 || !std::isfinite(z_step_m)) throw_usage("container z step " + std::to_string(z_step_m) + " m must be >= 0");
  if (height_m / z_step() > kMaxLevels) {
    std::ostringstream message;  // shortest form: a fine step is 1e-07, not 0.000000
    message << "container z step " << z_step() << " m gives more than " << kMaxLevels << " level sets in a height of " << height_m << " m";
    throw_usage(message.str());
  }
  if (cell_m > width_m || cell_m > length_m) {
    throw_usage("container cell size " + std::to_string(cell_m) + " m is larger than the container");
  }
  if (nx() > kMaxGridCells || ny() > kMaxGridCells) {
    throw_usage("container grid " + std::to_string(nx()) + " x " + std::to_string(ny()) + " cells exceeds " + std::to_string(kMaxGridCells) + " x " +
                std::to_string(kMaxGridCells));
  }
}

nlohmann::json to_json(const ContainerConfig& c) {
  return {{"width_m", c.width_m}, {"length_m", c.length_m}, {"height_m", c.height_m}, {"cell_m", c.cell_m}};
}

ContainerConfig container_from_json(const nlohmann::json& j) {
  ContainerConfig c;
  c.width_m = j.at("width_m").get<double>();
  c.length_m = j.at("length_m").get<double>();
  c.height_m = j.at("height_m").get<double>();
  c.cell_m = j.at("cell_m").get<double>();
  return c;
}

FootprintCells footprint_cells(const geometry::HeightMaps& maps, int grid_ny) {
  FootprintCells f;
  f.nx = maps.nx;
  f.ny = maps.ny;
  f.grid_ny = grid_ny;
  f.row_start.reserve(static_cast<std::size_t>(maps.nx) + 1);
  for (int i = 0; i < maps.nx; ++i) {
    f.row_start.push_back(static_cast<int>(f.cells.size()));
    for (int j = 0; j < maps.ny; ++j) {
      if (!maps.covers(i, j)) continue;
      const float bottom = maps.bottom[maps.index(i, j)];
      f.cells.push_back({i, j, bottom, maps.top[maps.index(i, j)]});
      f.grid_cells.push_back({i * grid_ny + j, -bottom});
      f.sum_top += f.cells.back().top;
    }
  }
  f.row_start.push_back(static_cast<int>(f.cells.size()));
  return f;
}

PackingModel::PackingModel(const catalog::Catalog& catalog, const ContainerConfig& config,
                           const std::vector<std::size_t>& catalog_indices, std::size_t workers,
                           const std::filesystem::path& cache_dir, PackingRules rules)
    : config_(config), catalog_(&catalog), indices_(catalog_indices), rules_(std::move(rules)) {
  config_.validate();
  if (indices_.empty()) {
    indices_.resize(catalog.size());
    std::iota(indices_.begin(), indices_.end(), std::size_t{0});
  }
  std::sort(indices_.begin(), indices_.end());
  indices_.erase(std::unique(indices_.begin(), indices_.end()), indices_.end());
  slot_.assign(catalog.size(), -1);
  objects_.resize(indices_.size());
  for (std::size_t k = 0; k < indices_.size(); ++k) {
    if (indices_[k] >= catalog.size()) throw_internal("PackingModel: catalog index out of range");
    slot_[indices_[k]] = static_cast<int>(k);
  }
  auto orientations = catalog::orientations_for(catalog, indices_, config_.cell_m, workers, cache_dir);
  parallel_for(indices_.size(), workers, [&](std::size_t k, std::size_t) {
    ObjectModel& m = objects_[k];
    m.catalog_index = indices_[k];
    m.object = &catalog.objects()[indices_[k]];
    m.orientations = std::move(orientations[k]);
    if (m.orientations.size() > static_cast<std::size_t>(kMaxOrientations)) m.orientations.resize(kMaxOrientations);
    for (const auto& o : m.orientations) m.footprints.push_back(footprint_cells(o.maps, config_.ny()));
    for (const auto& part : m.object->convex_parts) {
      m.part_shapes.emplace_back(geometry::convex_hull(part.vertices, m.object->source));
    }
    m.volume_m3 = m.object->mass.volume_m3;
    m.weight_kg = m.object->weight_kg;
  });
  if (rules_.avoid.size() > kMaxAvoidRules) throw_internal("PackingModel: more avoid rules than mask bits");
  const std::size_t n = indices_.size();
  avoid_.assign(n * n, 0);
  has_partners_.assign(n, 0);
  carries_nothing_.assign(n, 0);
  // Per object, the sides of each rule it matches, so the pair loop is bit operations only.
  std::vector<std::uint32_t> side_a(n, 0), side_b(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& object = *objects_[k].object;
    for (std::size_t r = 0; r < rules_.avoid.size(); ++r) {
      if (rules_.avoid[r].a.matches(object)) side_a[k] |= 1u << r;
      if (rules_.avoid[r].b.matches(object)) side_b[k] |= 1u << r;
    }
    for (const auto& selector : rules_.nothing_on_top_of) carries_nothing_[k] = carries_nothing_[k] || selector.matches(object);
  }
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      const std::uint32_t mask = (side_a[a] & side_b[b]) | (side_b[a] & side_a[b]);
      avoid_[a * n + b] = mask;
      if (mask != 0) has_partners_[a] = 1;
    }
  }
}

bool PackingModel::has(std::size_t catalog_index) const {
  return catalog_index < slot_.size() && slot_[catalog_index] >= 0;
}

const ObjectModel& PackingModel::object(std::size_t catalog_index) const {
  if (!has(catalog_index)) throw_internal("PackingModel: object " + std::to_string(catalog_index) + " is not in the model");
  return objects_[static_cast<std::size_t>(slot_[catalog_index])];
}

}  // namespace opapack::packing

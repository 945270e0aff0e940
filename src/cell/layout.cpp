#include "opapack/cell/layout.hpp"

#include <cmath>

#include <fmt/format.h>

#include "opapack/core/error.hpp"

namespace opapack::cell {

void CellLayout::validate() const {
  box.validate();
  if (!std::isfinite(wall_m) || wall_m <= 0) throw_usage(fmt::format("cell wall_m {} must be positive", wall_m));
  if (!box_origin.allFinite()) throw_usage("cell box_origin must be finite");
  if (regions.empty()) throw_usage("cell layout has no buffer regions");
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const TableRect& a = regions[r];
    if (!(a.x1 > a.x0 && a.y1 > a.y0)) {
      throw_usage(fmt::format("cell region {} [{}, {}) x [{}, {}) is empty", r, a.x0, a.x1, a.y0, a.y1));
    }
    for (std::size_t s = 0; s < r; ++s) {
      const TableRect& b = regions[s];
      if (a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1) throw_usage(fmt::format("cell regions {} and {} overlap", s, r));
    }
  }
  buffer_intrinsics.validate();
  box_intrinsics.validate();
}

Eigen::Isometry3d CellLayout::world_from_box() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = box_origin;
  return t;
}

}  // namespace opapack::cell

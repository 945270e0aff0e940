#include "opapack/packing/offsets.hpp"

#include <algorithm>

#include "opapack/core/error.hpp"

// The offset loops are most of an environment step's work: on x86-64, AVX2 clones double their
// width where the CPU has it. A subtraction and a max round alike at every width, so every clone
// gives the same floats. (Clang and the sanitizers build the one portable version.)
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define OPAPACK_WIDE_LOOPS __attribute__((target_clones("avx2", "default")))
#else
#define OPAPACK_WIDE_LOOPS
#endif

namespace opapack::packing {

CellRect offset_range(int nx, int ny, const geometry::HeightMaps& maps) {
  return {0, 0, std::max(0, nx - maps.nx + 1), std::max(0, ny - maps.ny + 1)};
}

CellRect affected_offsets(int nx, int ny, const geometry::HeightMaps& maps, const CellRect& changed) {
  const CellRect all = offset_range(nx, ny, maps);
  return {std::max(all.x0, changed.x0 - maps.nx + 1), std::max(all.y0, changed.y0 - maps.ny + 1), std::min(all.x1, changed.x1),
          std::min(all.y1, changed.y1)};
}

float z_limit(double lid_m, const geometry::HeightMaps& maps) {
  return static_cast<float>(lid_m + 1e-5) - maps.height_m;
}

OPAPACK_WIDE_LOOPS void evaluate_offsets(const std::vector<float>& hc, int ny, const FootprintCells& footprint, const CellRect& offsets,
                      float* z, float* covered_sum) {
  const int y0 = offsets.y0, count = offsets.y1 - offsets.y0;
  if (offsets.empty()) return;
  for (int x = offsets.x0; x < offsets.x1; ++x) {
    float* zrow = z + static_cast<std::ptrdiff_t>(x) * ny + y0;
    std::fill(zrow, zrow + count, 0.0f);
    float* srow = covered_sum ? covered_sum + static_cast<std::ptrdiff_t>(x) * ny + y0 : nullptr;
    if (srow) std::fill(srow, srow + count, 0.0f);
    for (const FootprintCell& c : footprint.cells) {
      const float* src = hc.data() + static_cast<std::ptrdiff_t>(x + c.i) * ny + y0 + c.j;
      const float b = c.bottom;
      for (int k = 0; k < count; ++k) zrow[k] = std::max(zrow[k], src[k] - b);
      if (srow) {
        for (int k = 0; k < count; ++k) srow[k] += src[k];
      }
    }
  }
}

OPAPACK_WIDE_LOOPS void update_offsets(const std::vector<float>& hc, const std::vector<float>& old_hc, int ny, const FootprintCells& footprint,
                    const CellRect& offsets, const CellRect& changed, float* z, float* covered_sum) {
  for (const FootprintCell& c : footprint.cells) {
    // Offsets whose covered cell (i, j) falls inside the changed rectangle.
    const int x0 = std::max(offsets.x0, changed.x0 - c.i), x1 = std::min(offsets.x1, changed.x1 - c.i);
    const int y0 = std::max(offsets.y0, changed.y0 - c.j), y1 = std::min(offsets.y1, changed.y1 - c.j);
    if (x0 >= x1 || y0 >= y1) continue;
    const int count = y1 - y0;
    const float b = c.bottom;
    for (int x = x0; x < x1; ++x) {
      const std::ptrdiff_t cell = static_cast<std::ptrdiff_t>(x + c.i) * ny + y0 + c.j;
      const float* src = hc.data() + cell;
      float* zrow = z + static_cast<std::ptrdiff_t>(x) * ny + y0;
      for (int k = 0; k < count; ++k) zrow[k] = std::max(zrow[k], src[k] - b);
      if (covered_sum) {
        const float* old = old_hc.data() + cell;
        float* srow = covered_sum + static_cast<std::ptrdiff_t>(x) * ny + y0;
        for (int k = 0; k < count; ++k) srow[k] += src[k] - old[k];
      }
    }
  }
}

void BufferOffsetMaps::reset(const PackingModel& model, const PackingState& state) {
  nx_ = model.config().nx();
  ny_ = model.config().ny();
  cells_ = model.config().cells();
  const std::size_t per_entry = static_cast<std::size_t>(kMaxOrientations) * cells_;
  entries_.resize(state.buffer().size() + 1);  // the buffer never grows past its first fill
  for (auto& entry : entries_) {
    entry.in_use = false;
    entry.z.assign(per_entry, 0.0f);
    if (with_covered_sum_) entry.covered_sum.assign(per_entry, 0.0f);
  }
  slot_entry_.assign(state.buffer().size(), 0);
  seen_hc_ = state.heightmap();
}

void BufferOffsetMaps::update(const PackingModel& model, const PackingState& state) {
  const auto& hc = state.heightmap();
  const auto& buffer = state.buffer();
  if (buffer.size() > slot_entry_.size()) throw_internal("offset maps: the buffer grew past its size at reset");
  // What changed since the last update, and whether it only rose (no physics).
  CellRect changed{nx_, ny_, 0, 0};
  bool monotone = true;
  for (int x = 0; x < nx_; ++x) {
    for (int y = 0; y < ny_; ++y) {
      const std::size_t k = static_cast<std::size_t>(x) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(y);
      if (hc[k] == seen_hc_[k]) continue;
      monotone = monotone && hc[k] > seen_hc_[k];
      changed = {std::min(changed.x0, x), std::min(changed.y0, y), std::max(changed.x1, x + 1), std::max(changed.y1, y + 1)};
    }
  }
  for (auto& entry : entries_) {
    entry.in_use = entry.in_use && std::any_of(buffer.begin(), buffer.end(),
                                               [&](const BufferEntry& e) { return e.serial == entry.serial; });
  }
  for (std::size_t slot = 0; slot < buffer.size(); ++slot) {
    std::size_t found = entries_.size();
    for (std::size_t e = 0; e < entries_.size(); ++e) {
      if (entries_[e].in_use && entries_[e].serial == buffer[slot].serial) found = e;
    }
    const bool fresh = found == entries_.size();
    if (fresh) {
      for (std::size_t e = 0; e < entries_.size() && found == entries_.size(); ++e) {
        if (!entries_[e].in_use) found = e;
      }
      if (found == entries_.size()) throw_internal("offset maps: more buffered objects than entries");
      entries_[found].in_use = true;
      entries_[found].serial = buffer[slot].serial;
    }
    slot_entry_[slot] = found;
    if (fresh || !changed.empty()) refresh(model.object(buffer[slot].object), entries_[found], fresh, hc, changed, monotone);
  }
  std::copy(hc.begin(), hc.end(), seen_hc_.begin());
}

void BufferOffsetMaps::refresh(const ObjectModel& object, Entry& entry, bool fresh, const std::vector<float>& hc,
                               const CellRect& changed, bool monotone) {
  for (std::size_t o = 0; o < object.orientations.size(); ++o) {
    const CellRect all = offset_range(nx_, ny_, object.orientations[o].maps);
    if (all.empty()) continue;
    float* z = entry.z.data() + o * cells_;
    float* covered = with_covered_sum_ ? entry.covered_sum.data() + o * cells_ : nullptr;
    if (fresh) {
      evaluate_offsets(hc, ny_, object.footprints[o], all, z, covered);
    } else if (monotone) {
      update_offsets(hc, seen_hc_, ny_, object.footprints[o], all, changed, z, covered);
    } else {
      // A settled scene can also lower cells: recompute the offsets that see the change.
      const CellRect affected = affected_offsets(nx_, ny_, object.orientations[o].maps, changed);
      if (!affected.empty()) evaluate_offsets(hc, ny_, object.footprints[o], affected, z, covered);
    }
  }
}

const float* BufferOffsetMaps::z(std::size_t slot, std::size_t o) const {
  return entries_[slot_entry_[slot]].z.data() + o * cells_;
}

const float* BufferOffsetMaps::covered_sum(std::size_t slot, std::size_t o) const {
  if (!with_covered_sum_) return nullptr;
  return entries_[slot_entry_[slot]].covered_sum.data() + o * cells_;
}

}  // namespace opapack::packing

#include "opapack/packing/offsets.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "opapack/core/error.hpp"
#include "wide_loops.hpp"

// The offset loops are most of an environment step's work: AVX2 doubles their width where the
// CPU has it. An addition, a max and a sum in a fixed order round alike at every width.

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

namespace {

// The loops do offsets kLanes at a time, each block's heights and sums held in vector
// registers while every covered cell is folded in.
constexpr int kLanes = 8;
using Lanes = float __attribute__((vector_size(kLanes * sizeof(float))));

// Vectors go by reference: passed by value they would change the ABI between the clones. The
// helpers are inlined so that they take each clone's instruction set.
[[gnu::always_inline]] inline void load(const float* p, Lanes& v) { std::memcpy(&v, p, sizeof v); }

// Stores lanes [from, to) of `v` at out[from, to). A whole block is one store: through a local
// array it goes via the stack.
[[gnu::always_inline]] inline void store(const Lanes& v, int from, int to, float* out) {
  if (from == 0 && to == kLanes) {
    std::memcpy(out, &v, sizeof v);
    return;
  }
  float lanes[kLanes];
  std::memcpy(lanes, &v, sizeof lanes);
  std::copy(lanes + from, lanes + to, out + from);
}

// Each block of offsets [y, y + kLanes) along a row, from offsets.y0: a block may start left
// of offsets.y0 or end right of offsets.y1, within offsets [0, y_end) whose cells lie in their
// own row; only its lanes inside `offsets` are stored (lanes [from, to)).
template <typename Block>
[[gnu::always_inline]] inline void for_each_block(const CellRect& offsets, int y_end, Block&& block) {
  for (int next = offsets.y0; next < offsets.y1; next += kLanes) {
    const int y = std::min(next, y_end - kLanes);
    block(y, next - y, std::min(kLanes, offsets.y1 - y));
  }
}

// Rows [x, x + Rows) of the offsets. Cells [max_first, max_last) of the footprint are folded
// into the placement heights (from 0, or from the heights already in z when kRaise); with
// kSum, every cell is folded into the covered sums (from 0, in the cells' order, so each sum adds
// its terms as one offset at a time would). Rows go together because each block's fold waits on
// the previous cell's: one block alone waits on the latency (perf), and four fill the pipeline.
template <std::size_t Rows, bool kRaise, bool kSum>
[[gnu::always_inline]] inline void fold_rows(const float* hc, int ny, const FootprintCells& footprint, const GridCell* max_first,
                                             const GridCell* max_last, const CellRect& offsets, int y_end, int x, float* z, float* covered_sum) {
  const GridCell* const begin = footprint.grid_cells.data();
  const GridCell* const end = begin + footprint.grid_cells.size();
  for_each_block(offsets, y_end, [&](int y, int from, int to) {
    const std::ptrdiff_t corner = static_cast<std::ptrdiff_t>(x) * ny + y;
    const float* rows[Rows];  // one base per row: each load is then base + the cell's offset
    Lanes height[Rows]{}, sum[Rows]{};
    for (std::size_t r = 0; r < Rows; ++r) {
      rows[r] = hc + corner + static_cast<std::ptrdiff_t>(r) * ny;
      if constexpr (kRaise) load(z + corner + static_cast<std::ptrdiff_t>(r) * ny, height[r]);
    }
    const auto add = [&](const GridCell* first, const GridCell* last) {
      for (const GridCell* c = first; c != last; ++c) {
        for (std::size_t r = 0; r < Rows; ++r) {
          Lanes h;
          load(rows[r] + c->offset, h);
          sum[r] += h;
        }
      }
    };
    if constexpr (kSum) add(begin, max_first);
    for (const GridCell* c = max_first; c != max_last; ++c) {
      for (std::size_t r = 0; r < Rows; ++r) {
        Lanes h;
        load(rows[r] + c->offset, h);
        const Lanes raised = h + c->negated_bottom;
        height[r] = height[r] < raised ? raised : height[r];  // std::max, lane by lane
        if constexpr (kSum) sum[r] += h;
      }
    }
    if constexpr (kSum) add(max_last, end);
    for (std::size_t r = 0; r < Rows; ++r) {
      const std::ptrdiff_t row = corner + static_cast<std::ptrdiff_t>(r) * ny;
      store(height[r], from, to, z + row);
      if constexpr (kSum) store(sum[r], from, to, covered_sum + row);
    }
  });
}

// The footprint cells that offset rows [x, x + rows) see in grid rows [row0, row1).
std::pair<const GridCell*, const GridCell*> cells_seeing_rows(const FootprintCells& footprint, int x, int rows, int row0, int row1) {
  const int first_row = std::clamp(row0 - x - rows + 1, 0, footprint.nx), last_row = std::clamp(row1 - x, 0, footprint.nx);
  const GridCell* cells = footprint.grid_cells.data();
  if (first_row >= last_row) return {cells, cells};
  return {cells + footprint.row_start[static_cast<std::size_t>(first_row)], cells + footprint.row_start[static_cast<std::size_t>(last_row)]};
}

// One fold over `offsets` (see fold_rows): the heights fold in the cells that offset rows see in
// grid rows [row0, row1) (all rows: every cell).
template <bool kRaise, bool kSum>
[[gnu::always_inline]] inline void fold(const std::vector<float>& hc, int ny, const FootprintCells& footprint, const CellRect& offsets,
                                        int row0, int row1, float* z, float* covered_sum) {
  const int y_end = ny - footprint.ny + 1;
  if (y_end < kLanes) {  // a footprint nearly as wide as the box: one offset at a time
    for (int x = offsets.x0; x < offsets.x1; ++x) {
      const auto [first, last] = cells_seeing_rows(footprint, x, 1, row0, row1);
      for (int y = offsets.y0; y < offsets.y1; ++y) {
        const std::size_t k = static_cast<std::size_t>(x * ny + y);
        const float* corner = hc.data() + k;
        float height = kRaise ? z[k] : 0.0f;
        for (const GridCell* c = first; c != last; ++c) height = std::max(height, corner[c->offset] + c->negated_bottom);
        z[k] = height;
        if constexpr (kSum) {
          float sum = 0.0f;
          for (const GridCell& c : footprint.grid_cells) sum += corner[c.offset];
          covered_sum[k] = sum;
        }
      }
    }
    return;
  }
  // Inlined, so that it takes the caller's clone's instruction set.
  const auto group = [&](auto rows, int x) __attribute__((always_inline)) {
    constexpr std::size_t kRows = decltype(rows)::value;
    const auto [first, last] = cells_seeing_rows(footprint, x, static_cast<int>(kRows), row0, row1);
    if (first != last || !kRaise || kSum) fold_rows<kRows, kRaise, kSum>(hc.data(), ny, footprint, first, last, offsets, y_end, x, z, covered_sum);
  };
  int x = offsets.x0;
  for (; x + 4 <= offsets.x1; x += 4) group(std::integral_constant<std::size_t, 4>{}, x);
  switch (offsets.x1 - x) {
    case 3: return group(std::integral_constant<std::size_t, 3>{}, x);
    case 2: return group(std::integral_constant<std::size_t, 2>{}, x);
    case 1: return group(std::integral_constant<std::size_t, 1>{}, x);
    default: return;
  }
}

void check_grid(const FootprintCells& footprint, int ny) {
  if (footprint.grid_ny != ny) {
    throw_internal("offset loops: a footprint indexed for rows of " + std::to_string(footprint.grid_ny) + " cells on a grid of rows of " +
                   std::to_string(ny));
  }
}

constexpr int kAllRows = std::numeric_limits<int>::max();

}  // namespace

OPAPACK_WIDE_LOOPS void evaluate_offsets(const std::vector<float>& hc, int ny, const FootprintCells& footprint, const CellRect& offsets,
                                         float* z, float* covered_sum) {
  if (offsets.empty()) return;
  check_grid(footprint, ny);
  if (covered_sum != nullptr) return fold<false, true>(hc, ny, footprint, offsets, 0, kAllRows, z, covered_sum);
  fold<false, false>(hc, ny, footprint, offsets, 0, kAllRows, z, nullptr);
}

OPAPACK_WIDE_LOOPS void raise_offsets(const std::vector<float>& hc, int ny, const FootprintCells& footprint, const CellRect& offsets,
                                      const CellRect& changed, float* z, float* covered_sum) {
  if (offsets.empty() || changed.empty()) return;
  check_grid(footprint, ny);
  if (covered_sum != nullptr) return fold<true, true>(hc, ny, footprint, offsets, changed.x0, changed.x1, z, covered_sum);
  fold<true, false>(hc, ny, footprint, offsets, changed.x0, changed.x1, z, nullptr);
}

void BufferOffsetMaps::reset(const PackingModel& model, const PackingState& state) {
  nx_ = model.config().nx();
  ny_ = model.config().ny();
  cells_ = model.config().cells();
  const std::size_t per_entry = static_cast<std::size_t>(kMaxOrientations) * cells_;
  entries_.resize(state.buffer().size() + 1);  // the buffer never grows past its first fill
  // Sized, not cleared: a fresh entry evaluates each orientation's whole offset range, and
  // nothing reads outside it (clearing took 6 MB of writes per episode).
  for (auto& entry : entries_) {
    entry.in_use = false;
    entry.z.resize(per_entry);
    if (with_covered_sum_) entry.covered_sum.resize(per_entry);
  }
  slot_entry_.assign(state.buffer().size(), 0);
  seen_hc_ = state.heightmap();
  occupied_ = {nx_, ny_, 0, 0};
  for (int x = 0; x < nx_; ++x) {
    for (int y = 0; y < ny_; ++y) {
      if (seen_hc_[static_cast<std::size_t>(x) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(y)] != 0.0f) occupied_ = bounding_union(occupied_, {x, y, x + 1, y + 1});
    }
  }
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
      changed = bounding_union(changed, {x, y, x + 1, y + 1});
    }
  }
  occupied_ = bounding_union(occupied_, changed);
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
    if (fresh || !changed.empty()) {
      refresh(model.object(buffer[slot].object), model.config().height_m, entries_[found], fresh, hc, changed, monotone);
    }
  }
  std::copy(hc.begin(), hc.end(), seen_hc_.begin());
}

namespace {

// What evaluate_offsets gives for an offset whose covered cells are all 0: its folds from 0
// (in any order: a max is exact), so the filled offsets equal evaluated ones to the bit. The
// covered sum there is +0.
float empty_floor_height(const FootprintCells& footprint) {
  float height = 0.0f;
  for (const GridCell& c : footprint.grid_cells) height = std::max(height, 0.0f + c.negated_bottom);
  return height;
}

// Whether every offset of row x (or column y) within `rect` is above `limit`.
bool row_above(const float* z, int ny, int x, const CellRect& rect, float limit) {
  const float* row = z + static_cast<std::ptrdiff_t>(x) * ny;
  return std::all_of(row + rect.y0, row + rect.y1, [limit](float v) { return v > limit; });
}
bool column_above(const float* z, int ny, int y, const CellRect& rect, float limit) {
  for (int x = rect.x0; x < rect.x1; ++x) {
    if (z[static_cast<std::ptrdiff_t>(x) * ny + y] <= limit) return false;
  }
  return true;
}

// Shrinks `live` past its border rows and columns whose offsets are all above `limit`.
void shrink_live(const float* z, int ny, float limit, CellRect& live) {
  bool shrunk = true;
  while (shrunk && !live.empty()) {
    shrunk = false;
    if (row_above(z, ny, live.x0, live, limit)) { ++live.x0; shrunk = true; }
    if (!live.empty() && row_above(z, ny, live.x1 - 1, live, limit)) { --live.x1; shrunk = true; }
    if (!live.empty() && column_above(z, ny, live.y0, live, limit)) { ++live.y0; shrunk = true; }
    if (!live.empty() && column_above(z, ny, live.y1 - 1, live, limit)) { --live.y1; shrunk = true; }
  }
}

}  // namespace

void BufferOffsetMaps::refresh(const ObjectModel& object, double lid_m, Entry& entry, bool fresh, const std::vector<float>& hc,
                               const CellRect& changed, bool monotone) {
  for (std::size_t o = 0; o < object.orientations.size(); ++o) {
    const auto& maps = object.orientations[o].maps;
    const CellRect all = offset_range(nx_, ny_, maps);
    CellRect& live = entry.live[o];
    if (all.empty()) {
      live = all;
      continue;
    }
    float* z = entry.z.data() + o * cells_;
    float* covered = with_covered_sum_ ? entry.covered_sum.data() + o * cells_ : nullptr;
    if (fresh) {
      // Offsets that see no occupied cell are the same at every one (most of them, early in an
      // episode, and all of them at its start): they are filled, the others evaluated.
      const float flat = empty_floor_height(object.footprints[o]);
      for (int x = all.x0; x < all.x1; ++x) {
        const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(x) * ny_;
        std::fill(z + row + all.y0, z + row + all.y1, flat);
        if (covered != nullptr) std::fill(covered + row + all.y0, covered + row + all.y1, 0.0f);
      }
      if (!occupied_.empty()) evaluate_offsets(hc, ny_, object.footprints[o], affected_offsets(nx_, ny_, maps, occupied_), z, covered);
      live = all;
    } else {
      // Only the offsets that see a changed cell are evaluated again. While cells only rise,
      // that is within `live`, and only the changed rows can raise a height; a settled scene
      // can also lower cells, and then the left-out offsets that see them may fit again.
      CellRect affected = affected_offsets(nx_, ny_, maps, changed);
      if (monotone) {
        affected = {std::max(affected.x0, live.x0), std::max(affected.y0, live.y0), std::min(affected.x1, live.x1),
                    std::min(affected.y1, live.y1)};
        raise_offsets(hc, ny_, object.footprints[o], affected, changed, z, covered);
      } else {
        live = all;
        evaluate_offsets(hc, ny_, object.footprints[o], affected, z, covered);
      }
    }
    // While cells only rise, an offset above the lid stays there: the rows and columns at the
    // border that hold only such offsets are left out of later rises. Outside `live`, z may be
    // lower than the truth but is above the lid; a drop evaluates them again.
    shrink_live(z, ny_, z_limit(lid_m, maps), live);
  }
}

const float* BufferOffsetMaps::z(std::size_t slot, std::size_t o) const {
  return entries_[slot_entry_[slot]].z.data() + o * cells_;
}

const CellRect& BufferOffsetMaps::fitting_range(std::size_t slot, std::size_t o) const { return entries_[slot_entry_[slot]].live[o]; }

const float* BufferOffsetMaps::covered_sum(std::size_t slot, std::size_t o) const {
  if (!with_covered_sum_) return nullptr;
  return entries_[slot_entry_[slot]].covered_sum.data() + o * cells_;
}

}  // namespace opapack::packing

#include "opapack/packing/candidates.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "opapack/packing/contours.hpp"
#include "opapack/packing/offsets.hpp"

namespace opapack::packing {
namespace {

// Convex vertices of a closed polygon (integer points). Collinear vertices are not convex.
void convex_vertices(const std::vector<BorderPoint>& polygon, std::vector<BorderPoint>& out) {
  const std::size_t n = polygon.size();
  if (n < 3) {
    out.insert(out.end(), polygon.begin(), polygon.end());
    return;
  }
  long twice_area = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const BorderPoint& a = polygon[k];
    const BorderPoint& b = polygon[(k + 1) % n];
    twice_area += static_cast<long>(a.col) * b.row - static_cast<long>(b.col) * a.row;
  }
  const long orientation = twice_area >= 0 ? 1 : -1;
  for (std::size_t k = 0; k < n; ++k) {
    const BorderPoint& prev = polygon[(k + n - 1) % n];
    const BorderPoint& cur = polygon[k];
    const BorderPoint& next = polygon[(k + 1) % n];
    const long cross = static_cast<long>(cur.col - prev.col) * (next.row - cur.row) - static_cast<long>(cur.row - prev.row) * (next.col - cur.col);
    if (cross * orientation > 0) out.push_back(cur);
  }
}

}  // namespace

void generate_candidates(const PackingModel& model, const PackingState& state, std::size_t object,
                         std::vector<Placement>& out, const CandidateOptions& options) {
  const ObjectModel& om = model.object(object);
  std::vector<float> z(state.heightmap().size(), 0.0f);
  const auto evaluate = [&](std::size_t o) {
    evaluate_offsets(state.heightmap(), state.ny(), om.footprints[o], offset_range(state.nx(), state.ny(), om.orientations[o].maps),
                     z.data(), nullptr);
    return static_cast<const float*>(z.data());
  };
  generate_candidates(model, state, object, evaluate, out, options);
}

namespace {

// cell[k] = 1 where row[k] is `level`, else 0. Apart, because the grid's bytes may alias
// anything: the restrict pointers and the count let the compiler vectorise it.
void mark_level(const int* __restrict row, std::int8_t* __restrict cell, int count, int level) {
  for (int k = 0; k < count; ++k) cell[k] = row[k] == level ? 1 : 0;
}

// Appends the candidates of `object` to `out` (unsorted) from each orientation's raw heights,
// tracing only the level sets whose cells changed since `kept` was filled (all of them when it
// is empty), and leaves in `kept` what this call traced.
void collect_candidates(const PackingModel& model, const PackingState& state, std::size_t object,
                        const std::function<const float*(std::size_t)>& z_of, std::vector<CandidateCache::OrientationLevels>& kept,
                        CandidateScratch& scratch, std::vector<Placement>& out, const CandidateOptions& options) {
  const int nx = state.nx(), ny = state.ny();
  const std::size_t cells = state.heightmap().size();
  const double step = model.config().z_step();
  OuterBorders& borders = scratch.borders;
  std::vector<BorderPoint>& simplified = scratch.simplified;
  std::vector<BorderPoint>& vertices = scratch.vertices;
  std::vector<char>& changed = scratch.changed;
  std::vector<std::int8_t>& grid = scratch.grid;
  grid.resize(static_cast<std::size_t>(nx + 2) * static_cast<std::size_t>(ny + 2));
  const ObjectModel& om = model.object(object);
  kept.resize(om.orientations.size());
  const auto index = [ny](int x, int y) { return static_cast<std::size_t>(x) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y); };
  for (std::size_t o = 0; o < om.orientations.size(); ++o) {
    const auto& maps = om.orientations[o].maps;
    const CellRect range = offset_range(nx, ny, maps);
    if (range.empty()) continue;
    CandidateCache::OrientationLevels& before = kept[o];
    const float* z = z_of(o);
    const float limit = z_limit(model.config().height_m, maps);
    // Quantise the offsets whose height changed since the last trace (all at the first), and
    // mark the levels they left or entered: the other level sets are the same, and so are their
    // contours. Each level keeps a window that holds its offsets; it grows as offsets enter and
    // is not shrunk as they leave (a larger window traces the same contours) until none is left.
    const bool incremental = before.traced;
    if (!incremental) {
      before.level.assign(cells, -1);
      before.z.resize(cells);
      before.levels = 0;
      before.windows.clear();
      before.members.clear();
    }
    // The level of a height: floor(z / step + 1e-6), where the cast is the floor for the
    // non-negative (the library floor is a call on baseline x86-64). No height under the lid is
    // above the lid's level, so the per-level arrays are sized once, before the scan.
    const auto level_of = [step, limit](float height) {
      if (height > limit) return -1;
      const double v = static_cast<double>(height) / step + 1e-6;
      return v >= 0 ? static_cast<int>(v) : static_cast<int>(std::floor(v));
    };
    const int top = level_of(limit);
    const auto level_slots = static_cast<std::size_t>(std::max(0, top + 1));
    if (before.windows.size() < level_slots) {
      before.windows.resize(level_slots, CellRect{nx, ny, 0, 0});
      before.members.resize(level_slots, 0);
    }
    changed.assign(std::max(before.levels, level_slots), 0);
    std::size_t used = before.levels;  // one past the highest level entered
    CellRect* windows = before.windows.data();
    int* members = before.members.data();
    char* level_changed = changed.data();
    const auto row_bytes = static_cast<std::size_t>(range.y1 - range.y0) * sizeof(float);
    for (int x = range.x0; x < range.x1; ++x) {
      if (incremental && std::memcmp(z + index(x, range.y0), before.z.data() + index(x, range.y0), row_bytes) == 0) continue;
      // Offsets that enter one level one after another along the row (most of them: a level
      // set is made of runs) are counted and added to its window once, as a run.
      int run_level = -1, run_first = 0, run_last = 0, run_count = 0;
      const auto end_run = [&] {
        if (run_count == 0) return;
        const auto l = static_cast<std::size_t>(run_level);
        level_changed[l] = 1;
        members[l] += run_count;
        used = std::max(used, l + 1);
        windows[l] = bounding_union(windows[l], {x, run_first, x + 1, run_last + 1});
        run_count = 0;
      };
      float last_z = std::numeric_limits<float>::quiet_NaN();  // neighbours often share a height: its level is kept
      int last_level = -1;
      for (int y = range.y0; y < range.y1; ++y) {
        const std::size_t k = index(x, y);
        if (incremental && z[k] == before.z[k]) continue;
        before.z[k] = z[k];
        if (z[k] != last_z) {
          last_z = z[k];
          last_level = level_of(last_z);
        }
        const int is = last_level;
        const int was = incremental ? before.level[k] : -1;
        if (is == was) continue;
        before.level[k] = is;
        if (was >= 0) {
          level_changed[was] = 1;
          --members[was];
        }
        if (is < 0) continue;
        if (is != run_level || run_count == 0) {
          end_run();
          run_level = is;
          run_first = y;
        }
        run_last = y;
        ++run_count;
      }
      end_run();
    }
    changed.resize(used);
    before.traced = true;
    // Levels taken anew keep their corner lists' memory from earlier objects.
    for (; before.levels < changed.size(); ++before.levels) {
      if (before.levels < before.corners.size()) {
        before.corners[before.levels].clear();
      } else {
        before.corners.emplace_back();
      }
    }
    for (std::size_t lv = 0; lv < before.levels; ++lv) {
      auto& corners = before.corners[lv];
      const bool retrace = changed[lv] != 0;  // changed holds every level in use
      if (retrace) corners.clear();
      if (retrace && before.members[lv] == 0) {
        before.windows[lv] = CellRect{nx, ny, 0, 0};  // every offset left: a window that starts afresh
      } else if (retrace) {
        const CellRect& b = before.windows[lv];
        // The window with a 1-cell zero frame; grid row r, column c hold offset (b.x0 + r - 1, b.y0 + c - 1).
        const int rows = b.x1 - b.x0 + 2, cols = b.y1 - b.y0 + 2;
        std::fill(grid.begin(), grid.begin() + static_cast<std::ptrdiff_t>(rows) * cols, std::int8_t{0});
        for (int x = b.x0; x < b.x1; ++x) {
          mark_level(before.level.data() + index(x, b.y0), grid.data() + static_cast<std::ptrdiff_t>(x - b.x0 + 1) * cols + 1,
                     b.y1 - b.y0, static_cast<int>(lv));
        }
        trace_outer_borders(grid.data(), rows, cols, borders);
        for (std::size_t c = 0; c < borders.size(); ++c) {
          vertices.clear();
          if (borders.length(c) >= 3) {
            simplify_closed_border(borders.data(c), borders.length(c), options.simplify_cells, simplified, scratch.dp_stack);
            convex_vertices(simplified, vertices);
          } else {
            vertices.assign(borders.data(c), borders.data(c) + borders.length(c));
          }
          for (const BorderPoint& p : vertices) corners.push_back({b.x0 + p.row - 1, b.y0 + p.col - 1});
        }
      }
      for (const auto& [x, y] : corners) out.push_back({object, static_cast<int>(o), x, y, z[index(x, y)]});
    }
  }
}

// Sorts one object's candidates by (z, orientation, x, y), drops repeats and keeps the lowest
// max_candidates. They differ in those four only, so each is sorted as one 64-bit key: z's bits
// (z >= 0, whose bits order as the floats do), then the orientation in 8 bits and x and y in 12
// bits each, which sorts several times faster than comparing the fields.
static_assert(kMaxOrientations <= 256 && kMaxGridCells <= 4096, "candidate sort keys: orientation or cell fields too narrow");
void sort_and_cut(std::vector<Placement>& out, const CandidateOptions& options, std::vector<std::uint64_t>& keys) {
  if (out.empty()) return;
  const std::size_t object = out.front().object;
  keys.clear();
  for (const Placement& p : out) {
    std::uint32_t z_bits = 0;
    std::memcpy(&z_bits, &p.z_m, sizeof z_bits);
    keys.push_back(std::uint64_t{z_bits} << 32 | static_cast<std::uint64_t>(p.orientation) << 24 | static_cast<std::uint64_t>(p.x) << 12 |
                   static_cast<std::uint64_t>(p.y));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  out.resize(std::min(keys.size(), options.max_candidates));
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto z_bits = static_cast<std::uint32_t>(keys[k] >> 32);
    float z = 0;
    std::memcpy(&z, &z_bits, sizeof z);
    out[k] = {object, static_cast<int>(keys[k] >> 24 & 0xff), static_cast<int>(keys[k] >> 12 & 0xfff), static_cast<int>(keys[k] & 0xfff), z};
  }
}

}  // namespace

void generate_candidates(const PackingModel& model, const PackingState& state, std::size_t object,
                         const std::function<const float*(std::size_t)>& z_of, std::vector<Placement>& out,
                         const CandidateOptions& options) {
  out.clear();
  std::vector<CandidateCache::OrientationLevels> none;
  CandidateScratch scratch;
  collect_candidates(model, state, object, z_of, none, scratch, out, options);
  sort_and_cut(out, options, scratch.keys);
}

void CandidateCache::reset() {
  for (auto& entry : entries_) entry.in_use = false;
}

void CandidateCache::generate(const PackingModel& model, const PackingState& state, std::size_t slot,
                              const std::function<const float*(std::size_t)>& z_of, std::vector<Placement>& out,
                              const CandidateOptions& options) {
  const BufferEntry& buffered = state.buffer().at(slot);
  Entry* entry = nullptr;
  for (auto& e : entries_) {
    if (e.in_use && e.serial == buffered.serial) entry = &e;
  }
  if (entry == nullptr) {  // a new object: take the place of one that left the buffer
    for (auto& e : entries_) {
      const bool buffered_still = e.in_use && std::any_of(state.buffer().begin(), state.buffer().end(),
                                                          [&](const BufferEntry& b) { return b.serial == e.serial; });
      if (!buffered_still) {
        entry = &e;
        break;
      }
    }
    if (entry == nullptr) entry = &entries_.emplace_back();
    entry->serial = buffered.serial;
    entry->in_use = true;
    for (auto& o : entry->orientations) o.traced = false;
  }
  out.clear();
  collect_candidates(model, state, buffered.object, z_of, entry->orientations, scratch_, out, options);
  sort_and_cut(out, options, scratch_.keys);
}

}  // namespace opapack::packing

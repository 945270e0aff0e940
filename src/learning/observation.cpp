#include "opapack/learning/observation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "opapack/core/error.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/geometry/sampling.hpp"
#include "opapack/packing/candidates.hpp"
#include "opapack/packing/metrics.hpp"
#include "opapack/packing/property_maps.hpp"

namespace opapack::learning {
namespace {

constexpr std::uint64_t kPointSeed = 0x0ba5e5eedULL;

std::size_t cell_index(int x, int y, int ny) {
  return static_cast<std::size_t>(x) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y);
}

/// The partner classes of an object: flags of the objects it must avoid by the rules that pair
/// two properties of kPartnerFlags. Rules by category or id, and rules on other flags, have no
/// partner map: the learned features do not see them (hard mode and the metrics do).
std::array<bool, kPartnerFlagCount> partner_classes(const packing::PackingRules& rules, const properties::Properties& p) {
  std::array<bool, kPartnerFlagCount> out{};
  using Kind = packing::ObjectSelector::Kind;
  for (const auto& rule : rules.avoid) {
    if (rule.a.kind != Kind::kProperty || rule.b.kind != Kind::kProperty) continue;
    const auto first = *properties::flag_from_name(rule.a.value), second = *properties::flag_from_name(rule.b.value);
    for (int f = 0; f < kPartnerFlagCount; ++f) {
      const auto flag = kPartnerFlags[static_cast<std::size_t>(f)];
      if ((p.get(first) && flag == second) || (p.get(second) && flag == first)) out[static_cast<std::size_t>(f)] = true;
    }
  }
  return out;
}

/// Cells a footprint grows by for the close test: a must-avoid object within d_close of the
/// footprint has a covered cell this near.
int close_grow_cells(double close_distance_m, double cell_m) {
  return static_cast<int>(std::ceil(close_distance_m / cell_m - 1e-9));
}

/// out[k] = max(out[k], in[k]) for k < n, as std::max. The restrict pointers let the compiler
/// vectorise it (the maps are heights: no NaN).
void max_into(float* __restrict out, const float* __restrict in, int n) {
  for (int k = 0; k < n; ++k) out[k] = out[k] < in[k] ? in[k] : out[k];
}

/// out = max of `in` (nx x ny, values >= 0) over [x - r, x + r] x [y - r, y + r], clipped to the
/// grid.
void dilate(const float* in, int nx, int ny, int r, float* rows, float* out) {
  for (int x = 0; x < nx; ++x) {
    const float* line = in + cell_index(x, 0, ny);
    float* row = rows + cell_index(x, 0, ny);
    std::copy(line, line + ny, row);
    for (int v = 1; v <= r && v < ny; ++v) {
      max_into(row, line + v, ny - v);
      max_into(row + v, line, ny - v);
    }
  }
  for (int x = 0; x < nx; ++x) {
    float* line = out + cell_index(x, 0, ny);
    std::copy(rows + cell_index(x, 0, ny), rows + cell_index(x + 1, 0, ny), line);
    for (int u = std::max(0, x - r); u <= std::min(nx - 1, x + r); ++u) {
      if (u != x) max_into(line, rows + cell_index(u, 0, ny), ny);  // row x is the copy itself
    }
  }
}

/// out[k] = max(a[k], b[k]) for k < n, as std::max; `a` and `b` may overlap each other.
void max_of(float* __restrict out, const float* a, const float* b, int n) {
  for (int k = 0; k < n; ++k) out[k] = a[k] < b[k] ? b[k] : a[k];
}

/// Sliding maximum over windows of w items of `count` items, each `len` floats `stride` apart
/// (single values along a row, or whole rows): out item i = max of items [i, i + w), for
/// i <= count - w. Windows double from 1 while they fit in w, and two overlapping ones of the
/// largest size make up w, so it takes log2(w) + 1 passes of contiguous, vectorised maxima.
/// `a` and `b` are scratch of count x stride floats.
void sliding_max(const float* in, int count, int len, int stride, int w, float* a, float* b, float* out) {
  const auto item = [stride](auto* base, int i) { return base + static_cast<std::ptrdiff_t>(i) * stride; };
  const float* current = in;
  int size = 1;
  for (; 2 * size <= w; size *= 2) {
    float* next = current == a ? b : a;
    for (int i = 0; i + 2 * size <= count; ++i) max_of(item(next, i), item(current, i), item(current, i + size), len);
    current = next;
  }
  for (int i = 0; i + w <= count; ++i) max_of(item(out, i), item(current, i), item(current, i + w - size), len);
}

/// out[x, y] = max of `in` over the fx x fy window from (x, y), for x <= nx - fx, y <= ny - fy.
/// Along y, then along x over whole rows. `a`, `b` and `rows` hold nx x ny floats each.
void window_max(const float* in, int nx, int ny, int fx, int fy, float* a, float* b, float* rows, float* out) {
  // Along y, the grid is taken as one row of nx x ny values: a window from y <= ny - fy stays in
  // its own row, and the windows that cross into the next row are never read. So each doubling
  // is one long vectorised pass, instead of one call per value.
  sliding_max(in, nx * ny, 1, 1, fy, a, b, rows);
  sliding_max(rows, nx, ny - fy + 1, ny, fx, a, b, out);
}

/// The partner classes of ObjectTable row `row` as a bit set (bit f: kPartnerFlags[f]).
std::uint32_t partner_mask(const ObjectTable& table, int row) {
  std::uint32_t mask = 0;
  for (int f = 0; f < kPartnerFlagCount; ++f) {
    if (table.partners[static_cast<std::size_t>(row) * kPartnerFlagCount + static_cast<std::size_t>(f)] != 0.0f) mask |= 1u << f;
  }
  return mask;
}

/// H_D^b of an object that must avoid the classes in `partners`: per cell the highest of their
/// partner maps (`maps` as in BufferObservation). Returns whether any cell is above 0.
bool avoidance_map(std::uint32_t partners, const std::vector<float>& maps, std::size_t cells, float* out) {
  std::fill(out, out + cells, 0.0f);
  for (int f = 0; f < kPartnerFlagCount; ++f) {
    if ((partners & (1u << f)) != 0) max_into(out, maps.data() + (2 + static_cast<std::size_t>(f)) * cells, static_cast<int>(cells));
  }
  return std::any_of(out, out + cells, [](float v) { return v > 0.0f; });
}

/// What the summary keeps of an object's fitting offsets: the lowest height and heightmap
/// increase, and among the offsets clear of must-avoid tops the lowest increase, with counts.
/// Four lanes of each (a vector register on every x86-64 and ARM64 CPU, where wider selects are
/// done lane by lane), because every step reads every fitting offset of every buffered object;
/// lane by lane the operations are the scalar ones, and minima and counts do not depend on the
/// order, so the result is a scalar loop's.
class OffsetTally {
 public:
  /// The terms of one orientation: offsets fit under `limit`, rise the heightmap by
  /// packing::heightmap_increase(*footprint, ...) and are clear unless
  /// window > max(z * inv_h - close, 0).
  struct Terms {
    const packing::FootprintCells* footprint;
    float limit, inv_h, close;
  };

  /// Folds offsets [0, n) of one row (heights, covered sums and, unless null, clearance window
  /// values) in; returns whether any of them fits.
  bool add_row(const float* z, const float* covered, const float* window, int n, const Terms& t) {
    Mask any{};
    // heightmap_increase's terms, lane by lane in its order, so each lane's float is its result
    const float cells = static_cast<float>(t.footprint->cells.size()), sum_top = t.footprint->sum_top;
    int k = 0;
    for (; k + kLanes <= n; k += kLanes) {
      Lanes zk, ck, wk{};
      std::memcpy(&zk, z + k, sizeof zk);
      std::memcpy(&ck, covered + k, sizeof ck);
      if (window != nullptr) std::memcpy(&wk, window + k, sizeof wk);
      const Mask fits = zk <= t.limit;
      const Lanes increase = cells * zk + sum_top - ck;
      best_z_ = select(fits & (zk < best_z_), zk, best_z_);
      best_increase_ = select(fits & (increase < best_increase_), increase, best_increase_);
      fitting_ -= fits;  // a true lane is -1
      Lanes raised = zk * t.inv_h - t.close;
      raised = select(raised < 0.0f, Lanes{}, raised);
      const Mask clear = fits & ~(wk > raised);
      best_clear_ = select(clear & (increase < best_clear_), increase, best_clear_);
      clear_ -= clear;
      any |= fits;
    }
    bool fits_any = false;
    for (int lane = 0; lane < kLanes; ++lane) fits_any |= any[lane] != 0;
    for (; k < n; ++k) {
      if (z[k] > t.limit) continue;
      fits_any = true;
      ++tail_.fitting;
      const float increase = packing::heightmap_increase(*t.footprint, z[k], covered[k]);
      tail_.best_z = std::min(tail_.best_z, z[k]);
      tail_.best_increase = std::min(tail_.best_increase, increase);
      if (window != nullptr && window[k] > std::max(z[k] * t.inv_h - t.close, 0.0f)) continue;
      ++tail_.clear;
      tail_.best_clear_increase = std::min(tail_.best_clear_increase, increase);
    }
    return fits_any;
  }

  struct Result {
    float best_z = std::numeric_limits<float>::infinity(), best_increase = best_z, best_clear_increase = best_z;
    std::size_t fitting = 0, clear = 0;
  };
  Result result() const {
    Result r = tail_;
    for (int lane = 0; lane < kLanes; ++lane) {
      r.best_z = std::min(r.best_z, best_z_[lane]);
      r.best_increase = std::min(r.best_increase, best_increase_[lane]);
      r.best_clear_increase = std::min(r.best_clear_increase, best_clear_[lane]);
      r.fitting += static_cast<std::size_t>(fitting_[lane]);
      r.clear += static_cast<std::size_t>(clear_[lane]);
    }
    return r;
  }

 private:
  static constexpr int kLanes = 4;
  using Lanes = float __attribute__((vector_size(kLanes * sizeof(float))));
  using Mask = std::int32_t __attribute__((vector_size(kLanes * sizeof(float))));
  /// a where `mask` is set, else b, lane by lane (masks are all ones or zero), in three bit operations.
  static Lanes select(const Mask& mask, const Lanes& a, const Lanes& b) {
    Mask ai, bi;
    std::memcpy(&ai, &a, sizeof ai);
    std::memcpy(&bi, &b, sizeof bi);
    const Mask chosen = (mask & ai) | (~mask & bi);
    Lanes out;
    std::memcpy(&out, &chosen, sizeof out);
    return out;
  }
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  Lanes best_z_ = kInf - Lanes{}, best_increase_ = best_z_, best_clear_ = best_z_;
  Mask fitting_{}, clear_{};
  Result tail_;
};

}  // namespace

ObjectTable build_object_table(const packing::PackingModel& model, int points) {
  if (points < 1) throw_usage("object table: points " + std::to_string(points) + " must be at least 1");
  ObjectTable table;
  table.points = points;
  const auto& config = model.config();
  const double scale = 1.0 / std::max({config.width_m, config.length_m, config.height_m});
  const double volume_scale = 10.0 / config.volume_m3();
  std::size_t max_index = 0;
  for (auto i : model.indices()) max_index = std::max(max_index, i);
  table.row_of.assign(model.indices().empty() ? 0 : max_index + 1, -1);
  for (const std::size_t index : model.indices()) {
    const packing::ObjectModel& object = model.object(index);
    table.row_of[index] = static_cast<int>(table.rows());
    Rng rng(Rng::derive_seed(kPointSeed, index));
    const auto samples = geometry::sample_surface({&object.object->mesh}, static_cast<std::size_t>(points), rng);
    const geometry::Aabb box = object.object->mesh.bounds();
    const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
    for (int k = 0; k < points; ++k) {
      const Eigen::Vector3d p = (samples[static_cast<std::size_t>(k) % samples.size()] - centre) * scale;
      for (int d = 0; d < 3; ++d) table.surface_points.push_back(static_cast<float>(p[d]));
    }
    const auto& props = object.object->properties;
    table.props.insert(table.props.end(),
                       {props.fragile ? 1.0f : 0.0f, props.soft ? 1.0f : 0.0f, props.sharp ? 1.0f : 0.0f,
                        static_cast<float>(props.density_level) / static_cast<float>(properties::kMaxDensityLevel),
                        static_cast<float>(object.volume_m3 * volume_scale)});
    for (const bool partner : partner_classes(model.rules(), props)) table.partners.push_back(partner ? 1.0f : 0.0f);
  }
  return table;
}

void avoidance_maps(const BufferObservation& observation, const ObjectTable& table, std::vector<float>& out) {
  const std::size_t cells = observation.maps.size() / kMaps;
  out.resize(observation.slots * cells);
  const auto mask_of = [&](std::size_t slot) {
    const int row = slot < observation.count ? observation.object_rows[slot] : -1;
    return row < 0 ? std::optional<std::uint32_t>() : std::optional<std::uint32_t>(partner_mask(table, row));
  };
  for (std::size_t slot = 0; slot < observation.slots; ++slot) {
    float* const map = out.data() + slot * cells;
    const std::optional<std::uint32_t> partners = mask_of(slot);
    if (!partners) {
      std::fill(map, map + cells, 0.0f);
      continue;
    }
    // A buffer often holds several objects of one class: an earlier slot's map is copied.
    std::size_t earlier = 0;
    while (earlier < slot && mask_of(earlier) != partners) ++earlier;
    if (earlier < slot) {
      std::copy(out.data() + earlier * cells, out.data() + (earlier + 1) * cells, map);
    } else {
      avoidance_map(*partners, observation.maps, cells, map);
    }
  }
}

bool BufferObservation::any_fits() const {
  return std::any_of(fits.begin(), fits.end(), [](std::uint8_t f) { return f != 0; });
}

Observer::Observer(const packing::PackingModel& model, const ObjectTable& table, const ObserverOptions& options)
    : model_(model), table_(table), options_(options) {}

void Observer::reset(const packing::PackingState& state) {
  offsets_.reset(model_, state);
  candidates_.reset();
}

void Observer::observe(const packing::PackingState& state, BufferObservation& out) {
  const auto& config = model_.config();
  const int nx = config.nx(), ny = config.ny();
  const std::size_t cells = config.cells();
  const auto& buffer = state.buffer();
  const float inv_h = static_cast<float>(1.0 / config.height_m);
  const double cell_area = config.cell_m * config.cell_m;
  if (out.slots < buffer.size()) out.slots = buffer.size();
  out.count = buffer.size();
  out.maps.assign(static_cast<std::size_t>(kMaps) * cells, 0.0f);
  out.object_rows.assign(out.slots, -1);
  out.fits.assign(out.slots, 0);
  out.summary.assign(out.slots * kSummary, 0.0f);

  const auto& hc = state.heightmap();
  for (std::size_t k = 0; k < cells; ++k) out.maps[k] = hc[k] * inv_h;
  const auto& placed = state.placed();
  const auto footprints = packing::scene_footprints(model_, placed);
  for (std::size_t p = 0; p < placed.size(); ++p) {
    if (!placed[p].inside) continue;
    const auto& props = model_.object(placed[p].placement.object).object->properties;
    if (props.fragile) packing::raise_to_top(footprints[p], nx, ny, inv_h, out.maps.data() + cells);
    for (int f = 0; f < kPartnerFlagCount; ++f) {
      if (props.get(kPartnerFlags[static_cast<std::size_t>(f)])) {
        packing::raise_to_top(footprints[p], nx, ny, inv_h, out.maps.data() + (2 + static_cast<std::size_t>(f)) * cells);
      }
    }
  }

  offsets_.update(model_, state);
  const float close = static_cast<float>(options_.close_distance_m) * inv_h;
  // The clearance windows depend on the partner maps alone: kept while those stay the same
  // (after most placements: only an object of a partner class changes them).
  const auto partner_maps = out.maps.begin() + 2 * static_cast<std::ptrdiff_t>(cells);
  if (!std::equal(partner_maps, out.maps.end(), windows_source_.begin(), windows_source_.end())) {
    windows_source_.assign(partner_maps, out.maps.end());
    dilated_keys_.clear();
    empty_keys_.clear();
    window_keys_.clear();
  }
  for (std::size_t slot = 0; slot < buffer.size(); ++slot) {
    const packing::ObjectModel& object = model_.object(buffer[slot].object);
    const int row = table_.row_of.at(buffer[slot].object);
    out.object_rows[slot] = row;
    const std::uint32_t partners = partner_mask(table_, row);

    OffsetTally tally;
    int fitting_orientations = 0;
    for (std::size_t o = 0; o < object.orientations.size(); ++o) {
      const auto& maps = object.orientations[o].maps;
      const packing::FootprintCells& footprint = object.footprints[o];
      const packing::CellRect& fitting = offsets_.fitting_range(slot, o);
      if (fitting.empty()) continue;
      const float* z = offsets_.z(slot, o);
      const float* covered = offsets_.covered_sum(slot, o);
      const float* window = options_.clearance_summary ? clearance_window(partners, maps.nx, maps.ny, out.maps) : nullptr;
      const OffsetTally::Terms terms{&footprint, packing::z_limit(config.height_m, maps), inv_h, close};
      bool fits = false;
      for (int x = fitting.x0; x < fitting.x1; ++x) {
        const std::size_t k = cell_index(x, fitting.y0, ny);
        fits |= tally.add_row(z + k, covered + k, window != nullptr ? window + k : nullptr, fitting.y1 - fitting.y0, terms);
      }
      fitting_orientations += fits ? 1 : 0;
    }
    const OffsetTally::Result offsets = tally.result();
    const float best_z = offsets.best_z, best_increase = offsets.best_increase, best_clear_increase = offsets.best_clear_increase;
    const std::size_t fitting_offsets = offsets.fitting, clear_offsets = offsets.clear;
    float* s = out.summary.data() + slot * kSummary;
    const double volume_ratio = object.volume_m3 * 10.0 / config.volume_m3();
    s[4] = static_cast<float>(volume_ratio);
    if (options_.clearance_summary) s[kGeometricSummary + 2] = 1.0f;
    if (fitting_orientations == 0) continue;
    const auto increase_share = [&](float increase) {
      return static_cast<float>(std::clamp(static_cast<double>(increase) * cell_area / std::max(object.volume_m3, 1e-9) / 4.0, 0.0, 1.0));
    };
    out.fits[slot] = 1;
    s[0] = 1.0f;
    s[1] = best_z * inv_h;
    s[2] = increase_share(best_increase);
    s[3] = static_cast<float>(fitting_orientations) / static_cast<float>(object.orientations.size());
    if (clear_offsets == 0 || !options_.clearance_summary) continue;
    s[kGeometricSummary] = 1.0f;
    s[kGeometricSummary + 1] = static_cast<float>(clear_offsets) / static_cast<float>(fitting_offsets);
    s[kGeometricSummary + 2] = increase_share(best_clear_increase);
  }
}

const float* Observer::clearance_window(std::uint32_t partners, int fx, int fy, const std::vector<float>& maps) {
  if (std::find(empty_keys_.begin(), empty_keys_.end(), partners) != empty_keys_.end()) return nullptr;
  const auto& config = model_.config();
  const int nx = config.nx(), ny = config.ny();
  const std::size_t cells = config.cells();
  for (std::size_t w = 0; w < window_keys_.size(); ++w) {
    const WindowKey& key = window_keys_[w];
    if (key.partners == partners && key.fx == fx && key.fy == fy) return windows_.data() + w * cells;
  }
  window_rows_.resize(cells);
  window_scratch_.resize(2 * cells);
  auto dilated = std::find(dilated_keys_.begin(), dilated_keys_.end(), partners);
  if (dilated == dilated_keys_.end()) {
    avoid_.resize(cells);
    if (!avoidance_map(partners, maps, cells, avoid_.data())) {
      empty_keys_.push_back(partners);
      return nullptr;
    }
    // H_D^b dilated by the close distance, so a window max over a footprint's cells answers the
    // place-feature test "a must-avoid top within d_close of this footprint".
    dilated_keys_.push_back(partners);
    dilated_.resize(dilated_keys_.size() * cells);
    dilate(avoid_.data(), nx, ny, close_grow_cells(options_.close_distance_m, config.cell_m), window_rows_.data(), dilated_.data() + (dilated_keys_.size() - 1) * cells);
    dilated = dilated_keys_.end() - 1;
  }
  const float* source = dilated_.data() + static_cast<std::size_t>(dilated - dilated_keys_.begin()) * cells;
  window_keys_.push_back({partners, fx, fy});
  windows_.resize(window_keys_.size() * cells);
  float* window = windows_.data() + (window_keys_.size() - 1) * cells;
  window_max(source, nx, ny, fx, fy, window_scratch_.data(), window_scratch_.data() + cells, window_rows_.data(), window);
  return window;
}

void Observer::candidate_placements(const packing::PackingState& state, std::size_t slot, std::vector<packing::Placement>& out) const {
  packing::CandidateOptions candidate_options;
  candidate_options.max_candidates = options_.max_candidates;
  // The offset maps observe() brought up to date already hold every orientation's heights.
  candidates_.generate(model_, state, slot, [&](std::size_t o) { return offsets_.z(slot, o); }, out, candidate_options);
}

void Observer::observe_candidates(const packing::PackingState& state, const BufferObservation& observation, std::size_t slot,
                                  CandidateObservation& out) const {
  const auto& config = model_.config();
  const int nx = config.nx(), ny = config.ny();
  const std::size_t cells = config.cells();
  const std::size_t object_index = state.buffer().at(slot).object;
  candidate_placements(state, slot, out.placements);
  const std::size_t n = out.placements.size();
  out.pose.assign(n * kPose, 0.0f);
  out.place.assign(n * kPlace, 0.0f);
  if (n == 0) return;

  const packing::ObjectModel& object = model_.object(object_index);
  const auto& hc = state.heightmap();
  const double h = config.height_m;
  const auto tol = static_cast<float>(options_.contact_tolerance_m);
  const auto close = static_cast<float>(options_.close_distance_m / h);  // in units of H, like the maps
  const float inv_h = static_cast<float>(1.0 / h);
  const double volume_scale = 10.0 / config.volume_m3();
  const double cell_volume = config.cell_m * config.cell_m;
  const int grow = close_grow_cells(options_.close_distance_m, config.cell_m);
  const float* fragile_map = observation.maps.data() + cells;
  std::vector<float>& avoid = candidate_avoid_;
  avoid.resize(cells);
  avoidance_map(partner_mask(table_, table_.row_of.at(object_index)), observation.maps, cells, avoid.data());

  for (std::size_t c = 0; c < n; ++c) {
    const packing::Placement& p = out.placements[c];
    const auto& orientation = object.orientations[static_cast<std::size_t>(p.orientation)];
    const auto& maps = orientation.maps;
    const auto& footprint = object.footprints[static_cast<std::size_t>(p.orientation)];
    float* pose = out.pose.data() + c * kPose;
    pose[0] = static_cast<float>(maps.nx * config.cell_m / config.width_m);
    pose[1] = static_cast<float>(maps.ny * config.cell_m / config.length_m);
    pose[2] = maps.height_m * inv_h;
    pose[3] = static_cast<float>(orientation.probability);
    pose[4] = static_cast<float>(orientation.pose) / 4.0f;

    double increase = 0, gap = 0;
    int contact = 0, fragile_contact = 0, fragile_below = 0;
    for (const packing::FootprintCell& fc : footprint.cells) {
      const std::size_t k = cell_index(p.x + fc.i, p.y + fc.j, ny);
      const float bottom = p.z_m + fc.bottom;
      increase += static_cast<double>(p.z_m + fc.top - hc[k]);
      gap += static_cast<double>(bottom - hc[k]);
      const bool touches = bottom - hc[k] <= tol;
      contact += touches ? 1 : 0;
      const bool fragile_top = fragile_map[k] > 0.0f && fragile_map[k] * static_cast<float>(h) >= hc[k] - tol;
      fragile_contact += touches && fragile_top ? 1 : 0;
      fragile_below += fragile_map[k] > 0.0f ? 1 : 0;
    }
    const auto covered = static_cast<double>(std::max<std::size_t>(footprint.cells.size(), 1));
    float* f = out.place.data() + c * kPlace;
    f[0] = static_cast<float>((p.x + 0.5 * maps.nx) / nx);
    f[1] = static_cast<float>((p.y + 0.5 * maps.ny) / ny);
    f[2] = p.z_m * inv_h;
    f[3] = (p.z_m + maps.height_m) * inv_h;
    f[4] = static_cast<float>(increase * cell_volume * volume_scale);
    f[5] = static_cast<float>((increase * cell_volume - object.volume_m3) * volume_scale);
    f[6] = static_cast<float>(contact / covered);
    f[7] = static_cast<float>(gap / covered / h);
    f[8] = static_cast<float>((p.x == 0) + (p.y == 0) + (p.x + maps.nx == nx) + (p.y + maps.ny == ny)) / 4.0f;
    f[9] = p.z_m <= tol ? 1.0f : 0.0f;
    f[10] = static_cast<float>(fragile_contact / covered);
    f[11] = static_cast<float>(fragile_below / covered);
    // Must-avoid objects near the footprint: any whose top reaches above z - d_close.
    const float level = p.z_m * inv_h - close;
    int near = 0, ring_cells = 0;
    bool near_wide = false;
    float excess = -1.0f;
    for (int x = std::max(0, p.x - grow - 1); x < std::min(nx, p.x + maps.nx + grow + 1); ++x) {
      for (int y = std::max(0, p.y - grow - 1); y < std::min(ny, p.y + maps.ny + grow + 1); ++y) {
        const float a = avoid[cell_index(x, y, ny)];
        const bool inner = x >= p.x - grow && x < p.x + maps.nx + grow && y >= p.y - grow && y < p.y + maps.ny + grow;
        const bool hit = a > 0.0f && a > level;
        if (inner) {
          ++ring_cells;
          near += hit ? 1 : 0;
          if (a > 0.0f) excess = std::max(excess, std::clamp(a - p.z_m * inv_h, -1.0f, 1.0f));
        }
        near_wide = near_wide || hit;
      }
    }
    f[12] = near > 0 ? 1.0f : 0.0f;
    f[13] = ring_cells > 0 ? static_cast<float>(near) / static_cast<float>(ring_cells) : 0.0f;
    f[14] = near_wide ? 1.0f : 0.0f;
    f[15] = excess;
  }
}

}  // namespace opapack::learning

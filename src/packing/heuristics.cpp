// The four heuristics of the method table. Each searches every orientation and every grid
// offset of every buffered object. Per-object offset maps (placement height and covered-height
// sum) are kept across steps: after a placement only the cells that rose are folded in, so a
// step costs |changed cells| x |footprint| per orientation instead of |offsets| x |footprint|;
// when cells also dropped (a settled physics scene), only the offsets that see them are recomputed.
// All scratch is allocated in reset(), none in decide().
#include <algorithm>
#include <limits>

#include "opapack/core/error.hpp"
#include "opapack/packing/offsets.hpp"
#include "opapack/packing/policy.hpp"

namespace opapack::packing {
namespace {

enum class Rule { kFirstFit, kDbl, kMinZ, kHm };

class HeuristicPolicy final : public Policy {
 public:
  HeuristicPolicy(Rule rule, std::string name) : rule_(rule), name_(std::move(name)) {}
  std::string name() const override { return name_; }

  void reset(const PackingModel& model, const PackingState& state) override {
    nx_ = model.config().nx();
    ny_ = model.config().ny();
    lid_m_ = model.config().height_m;
    cells_ = model.config().cells();
    const std::size_t per_entry = static_cast<std::size_t>(kMaxOrientations) * cells_;
    caches_.resize(state.buffer().size() + 1);  // the buffer never grows past its first fill
    for (auto& cache : caches_) {
      cache.in_use = false;
      cache.z.assign(per_entry, 0.0f);
      if (rule_ == Rule::kHm) cache.covered_sum.assign(per_entry, 0.0f);
    }
    seen_hc_ = state.heightmap();
  }

  Decision decide(const PackingModel& model, const PackingState& state) override {
    const auto& hc = state.heightmap();
    const auto& buffer = state.buffer();
    // What changed since the last decision, and whether it only rose (no physics).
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
    for (auto& cache : caches_) {
      cache.in_use = cache.in_use && std::any_of(buffer.begin(), buffer.end(),
                                                 [&](const BufferEntry& e) { return e.serial == cache.serial; });
    }
    for (const BufferEntry& entry : buffer) refresh(model.object(entry.object), entry.serial, hc, changed, monotone);
    std::copy(hc.begin(), hc.end(), seen_hc_.begin());

    Decision best;
    Key best_key{};
    for (std::size_t slot = 0; slot < buffer.size(); ++slot) {
      const ObjectModel& object = model.object(buffer[slot].object);
      const Cache& cache = find(buffer[slot].serial);
      for (std::size_t o = 0; o < object.orientations.size(); ++o) {
        const auto& maps = object.orientations[o].maps;
        const float limit = z_limit(lid_m_, maps);
        const float cells = static_cast<float>(object.footprints[o].cells.size());
        const float sum_top = object.footprints[o].sum_top;
        const float* z = cache.z.data() + o * cells_;
        const float* covered = rule_ == Rule::kHm ? cache.covered_sum.data() + o * cells_ : nullptr;
        const CellRect all = offset_range(nx_, ny_, maps);
        for (int x = all.x0; x < all.x1; ++x) {
          for (int y = all.y0; y < all.y1; ++y) {
            const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(x) * ny_ + y;
            if (z[k] > limit) continue;
            const float increase = covered ? cells * z[k] + sum_top - covered[k] : 0.0f;
            const Key key = make_key(z[k], increase, x, y);
            if (best.status == DecisionStatus::kPlace && !(key < best_key)) continue;
            best_key = key;
            best.status = DecisionStatus::kPlace;
            best.buffer_slot = slot;
            best.placement = {buffer[slot].object, static_cast<int>(o), x, y, z[k]};
            if (rule_ == Rule::kFirstFit) return best;
          }
        }
      }
    }
    return best;
  }

 private:
  struct Cache {
    bool in_use = false;
    std::uint64_t serial = 0;
    std::vector<float> z, covered_sum;
  };
  // Lexicographic score; smaller is better. The scan order breaks remaining ties.
  struct Key {
    float a = 0, b = 0, c = 0;
    bool operator<(const Key& o) const { return a < o.a || (a == o.a && (b < o.b || (b == o.b && c < o.c))); }
  };

  Key make_key(float z, float increase, int x, int y) const {
    switch (rule_) {
      case Rule::kFirstFit: return {};
      case Rule::kDbl: return {z, static_cast<float>(x), static_cast<float>(y)};
      case Rule::kMinZ: return {z, 0, 0};
      case Rule::kHm: return {increase, 0, 0};
    }
    return {};
  }

  const Cache& find(std::uint64_t serial) const {
    for (const auto& cache : caches_) {
      if (cache.in_use && cache.serial == serial) return cache;
    }
    throw_internal("heuristic: buffered object without a cache");
  }

  void refresh(const ObjectModel& object, std::uint64_t serial, const std::vector<float>& hc, const CellRect& changed,
               bool monotone) {
    Cache* cache = nullptr;
    for (auto& c : caches_) {
      if (c.in_use && c.serial == serial) cache = &c;
    }
    const bool fresh = cache == nullptr;
    if (fresh) {
      for (auto& c : caches_) {
        if (!c.in_use) {
          cache = &c;
          break;
        }
      }
      if (cache == nullptr) throw_internal("heuristic: more buffered objects than caches");
      cache->in_use = true;
      cache->serial = serial;
    } else if (changed.empty()) {
      return;
    }
    float* covered_base = rule_ == Rule::kHm ? cache->covered_sum.data() : nullptr;
    for (std::size_t o = 0; o < object.orientations.size(); ++o) {
      const CellRect all = offset_range(nx_, ny_, object.orientations[o].maps);
      if (all.empty()) continue;
      float* z = cache->z.data() + o * cells_;
      float* covered = covered_base ? covered_base + o * cells_ : nullptr;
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

  Rule rule_;
  std::string name_;
  int nx_ = 0, ny_ = 0;
  std::size_t cells_ = 0;
  double lid_m_ = 0;
  std::vector<Cache> caches_;
  std::vector<float> seen_hc_;
};

}  // namespace

const std::vector<std::string>& heuristic_names() {
  static const std::vector<std::string> names = {"firstfit", "dbl", "minz", "hm"};
  return names;
}

std::unique_ptr<Policy> make_heuristic(const std::string& name) {
  if (name == "firstfit") return std::make_unique<HeuristicPolicy>(Rule::kFirstFit, name);
  if (name == "dbl") return std::make_unique<HeuristicPolicy>(Rule::kDbl, name);
  if (name == "minz") return std::make_unique<HeuristicPolicy>(Rule::kMinZ, name);
  if (name == "hm") return std::make_unique<HeuristicPolicy>(Rule::kHm, name);
  std::string known;
  for (const auto& n : heuristic_names()) known += (known.empty() ? "" : ", ") + n;
  throw_usage("unknown method '" + name + "' (known: " + known + ")");
}

}  // namespace opapack::packing

// The four heuristics of the method table. Each searches every orientation and every grid
// offset of every buffered object. Per-object offset maps are kept across steps and only the
// offsets whose footprint touches the last placement are recomputed; all scratch is allocated
// in reset(), none in decide().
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
    const std::size_t per_entry = static_cast<std::size_t>(kMaxOrientations) * model.config().cells();
    caches_.resize(state.buffer().size() + 1);  // the buffer never grows past its first fill
    for (auto& cache : caches_) {
      cache.in_use = false;
      cache.z.assign(per_entry, kInvalidZ);
      if (rule_ == Rule::kHm) cache.increase.assign(per_entry, 0.0f);
    }
    seen_revision_ = state.revision();
  }

  Decision decide(const PackingModel& model, const PackingState& state) override {
    const auto& buffer = state.buffer();
    const bool incremental = state.revision() == seen_revision_ + 1;
    const bool unchanged = state.revision() == seen_revision_;
    seen_revision_ = state.revision();
    // Free caches of entries that left the buffer.
    for (auto& cache : caches_) {
      if (!cache.in_use) continue;
      const bool present = std::any_of(buffer.begin(), buffer.end(), [&](const BufferEntry& e) { return e.serial == cache.serial; });
      cache.in_use = present;
    }
    Decision best;
    Key best_key{};
    for (std::size_t slot = 0; slot < buffer.size(); ++slot) {
      const BufferEntry& entry = buffer[slot];
      Cache& cache = cache_for(entry);
      const ObjectModel& object = model.object(entry.object);
      const bool fresh = !cache.in_use;
      cache.in_use = true;
      cache.serial = entry.serial;
      for (std::size_t o = 0; o < object.orientations.size(); ++o) {
        const auto& maps = object.orientations[o].maps;
        float* z = cache.z.data() + o * state.heightmap().size();
        float* increase = rule_ == Rule::kHm ? cache.increase.data() + o * state.heightmap().size() : nullptr;
        CellRect region = offset_range(nx_, ny_, maps);
        if (!fresh && incremental) region = affected_offsets(nx_, ny_, maps, state.last_change());
        if (fresh || !unchanged) {
          if (!region.empty()) evaluate_offsets(state.heightmap(), ny_, lid_m_, maps, region, z, increase);
        }
        const CellRect all = offset_range(nx_, ny_, maps);
        for (int x = all.x0; x < all.x1; ++x) {
          for (int y = all.y0; y < all.y1; ++y) {
            const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(x) * ny_ + y;
            if (z[k] == kInvalidZ) continue;
            const Key key = make_key(z[k], increase ? increase[k] : 0.0f, x, y);
            if (best.status == DecisionStatus::kPlace && !(key < best_key)) continue;
            best_key = key;
            best.status = DecisionStatus::kPlace;
            best.buffer_slot = slot;
            best.placement = {entry.object, static_cast<int>(o), x, y, z[k]};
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
    std::vector<float> z, increase;
  };
  // Lexicographic score; smaller is better. Scan order breaks remaining ties.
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

  Cache& cache_for(const BufferEntry& entry) {
    for (auto& cache : caches_) {
      if (cache.in_use && cache.serial == entry.serial) return cache;
    }
    for (auto& cache : caches_) {
      if (!cache.in_use) return cache;
    }
    throw_internal("heuristic: more buffered objects than caches");
  }

  Rule rule_;
  std::string name_;
  int nx_ = 0, ny_ = 0;
  double lid_m_ = 0;
  std::vector<Cache> caches_;
  std::uint64_t seen_revision_ = 0;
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

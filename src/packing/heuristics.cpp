// The four heuristics of the method table. Each searches every orientation and every grid
// offset of every buffered object, on offset maps kept incrementally across steps
// (BufferOffsetMaps), so a step costs |offsets that see a changed cell| x |footprint| per
// orientation instead of |offsets| x |footprint|. decide() is rank() for one choice. All
// scratch is allocated in reset(), none in decide().
#include <algorithm>
#include <limits>

#include "opapack/core/error.hpp"
#include "opapack/packing/offsets.hpp"
#include "opapack/packing/policy.hpp"

namespace opapack::packing {
namespace {

enum class Rule { kFirstFit, kDbl, kMinZ, kHm };

// Rankings a search asks for are a few choices long: room for them is made once, in reset().
constexpr std::size_t kRankReserve = 64;

class HeuristicPolicy final : public Policy {
 public:
  HeuristicPolicy(Rule rule, std::string name) : rule_(rule), name_(std::move(name)), offsets_(rule == Rule::kHm) {}
  std::string name() const override { return name_; }

  void reset(const PackingModel& model, const PackingState& state) override {
    ny_ = model.config().ny();
    lid_m_ = model.config().height_m;
    offsets_.reset(model, state);
    ranked_.reserve(kRankReserve);
    decided_.reserve(kRankReserve);
  }

  void rank(const PackingModel& model, const PackingState& state, std::size_t count, const ChoiceFilter& admissible,
            std::vector<ScoredChoice>& out) override {
    out.clear();
    ranked_.clear();
    if (count == 0) return;
    const auto& buffer = state.buffer();
    offsets_.update(model, state);
    for (std::size_t slot = 0; slot < buffer.size(); ++slot) {
      const ObjectModel& object = model.object(buffer[slot].object);
      for (std::size_t o = 0; o < object.orientations.size(); ++o) {
        const auto& maps = object.orientations[o].maps;
        const float limit = z_limit(lid_m_, maps);
        const FootprintCells& footprint = object.footprints[o];
        const float* z = offsets_.z(slot, o);
        const float* covered = offsets_.covered_sum(slot, o);
        const CellRect& fitting = offsets_.fitting_range(slot, o);
        for (int x = fitting.x0; x < fitting.x1; ++x) {
          for (int y = fitting.y0; y < fitting.y1; ++y) {
            const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(x) * ny_ + y;
            if (z[k] > limit) continue;
            const float increase = covered ? heightmap_increase(footprint, z[k], covered[k]) : 0.0f;
            const Key key = make_key(z[k], increase, x, y);
            // Among equal keys the first in scan order ranks first (first-fit is scan order).
            if (ranked_.size() == count && !(key < ranked_.back().first)) continue;
            const Placement placement{buffer[slot].object, static_cast<int>(o), x, y, z[k]};
            if (!admissible(slot, placement)) continue;
            if (ranked_.size() == count) ranked_.pop_back();
            const auto at = std::upper_bound(ranked_.begin(), ranked_.end(), key,
                                             [](const Key& a, const std::pair<Key, ScoredChoice>& b) { return a < b.first; });
            ranked_.insert(at, {key, ScoredChoice{slot, placement, 0.0}});
            if (rule_ == Rule::kFirstFit && ranked_.size() == count) return emit(out);
          }
        }
      }
    }
    emit(out);
  }

  Decision decide(const PackingModel& model, const PackingState& state) override { return first_ranked(*this, model, state, decided_); }

 private:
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

  void emit(std::vector<ScoredChoice>& out) const {
    for (std::size_t i = 0; i < ranked_.size(); ++i) {
      out.push_back(ranked_[i].second);
      out.back().score = -static_cast<double>(i);
    }
  }

  Rule rule_;
  std::string name_;
  std::vector<std::pair<Key, ScoredChoice>> ranked_;  // best first
  std::vector<ScoredChoice> decided_;
  BufferOffsetMaps offsets_;
  int ny_ = 0;
  double lid_m_ = 0;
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

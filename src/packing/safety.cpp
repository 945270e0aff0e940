#include "opapack/packing/safety.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "opapack/core/error.hpp"
#include "opapack/packing/candidates.hpp"
#include "opapack/packing/metrics.hpp"

namespace opapack::packing {
namespace {

constexpr double kContactToleranceM = MetricsConfig{}.contact_tolerance_m;
// On a 1 cm grid, box-like objects one cell apart sit exactly d_close apart, where the
// distance's rounding (which differs with the order of the pair) decides; hard safety keeps
// this much farther, so the metric, whatever its order, never finds the pair close.
constexpr double kSafetyMarginM = 1e-5;

// Whether the object of `placement` would rest on an object that carries nothing, or push a
// fragile object's load over the rules' limit. Its weight goes to the objects its bottom meets
// in proportion to contact cells, and on down the scene's support graph, as in the metric.
bool breaks_load_rules(const PackingModel& model, const PackingState& state, const Placement& placement) {
  const PackingRules& rules = model.rules();
  if (rules.nothing_on_top_of.empty() && !rules.max_fragile_load_kg) return false;
  const auto& placed = state.placed();
  const auto footprints = scene_footprints(model, placed);
  const auto& maps = model.object(placement.object).orientations[static_cast<std::size_t>(placement.orientation)].maps;
  const auto tol = static_cast<float>(kContactToleranceM);
  std::vector<double> direct(placed.size(), 0.0);
  double contact_cells = 0;
  for (int i = 0; i < maps.nx; ++i) {
    for (int j = 0; j < maps.ny; ++j) {
      if (!maps.covers(i, j)) continue;
      const float bottom = placement.z_m + maps.bottom[maps.index(i, j)];
      if (bottom <= tol) contact_cells += 1;  // the floor
      const int cx = placement.x + i, cy = placement.y + j;
      for (std::size_t k = 0; k < placed.size(); ++k) {
        const GridFootprint& below = footprints[k];
        const int bi = cx - below.x, bj = cy - below.y;
        if (bi < 0 || bj < 0 || bi >= below.nx || bj >= below.ny || !below.maps->covers(bi, bj)) continue;
        if (std::abs(bottom - below.top(bi, bj)) > tol) continue;
        if (model.carries_nothing(placed[k].placement.object)) return true;
        direct[k] += 1;
        contact_cells += 1;
      }
    }
  }
  if (!rules.max_fragile_load_kg || contact_cells == 0) return false;
  const SupportGraph graph = support_graph(footprints, [&] {
    std::vector<double> weights;
    for (const auto& p : placed) weights.push_back(p.inside ? model.object(p.placement.object).weight_kg : 0.0);
    return weights;
  }(), kContactToleranceM);
  // The added weight flows down from the highest object, as support_graph orders the scene.
  std::vector<std::size_t> order(placed.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return footprints[a].z > footprints[b].z || (footprints[a].z == footprints[b].z && a > b);
  });
  const double weight = model.object(placement.object).weight_kg;
  std::vector<double> added(placed.size(), 0.0);
  for (std::size_t k = 0; k < placed.size(); ++k) added[k] = weight * direct[k] / contact_cells;
  for (const std::size_t k : order) {
    if (added[k] <= 0) continue;
    for (const auto& [supporter, share] : graph.support[k].supporters) {
      if (supporter >= 0) added[static_cast<std::size_t>(supporter)] += added[k] * share;
    }
    if (model.object(placed[k].placement.object).object->properties.fragile &&
        graph.load_kg[k] + added[k] > *rules.max_fragile_load_kg + 1e-9) {
      return true;
    }
  }
  return false;
}

}  // namespace

void SafetyOptions::validate() const {
  if (!std::isfinite(close_distance_m) || close_distance_m <= 0) {
    throw_usage("hard safety: close distance " + std::to_string(close_distance_m) + " m must be positive");
  }
  if (!(margin_m >= 0 && margin_m <= 0.1)) {
    throw_usage("hard safety: margin " + std::to_string(margin_m) + " m must be in 0..0.1 m");
  }
  if (lookahead_depth < 1 || lookahead_depth > 4) {
    throw_usage("lookahead depth " + std::to_string(lookahead_depth) + " must be in 1..4");
  }
  if (lookahead_width < 1 || lookahead_width > 16) {
    throw_usage("lookahead width " + std::to_string(lookahead_width) + " must be in 1..16");
  }
}

bool is_safe_placement(const PackingModel& model, const PackingState& state, const Placement& placement,
                       double close_distance_m) {
  return !breaks_avoidance(model, state, placement, close_distance_m + kSafetyMarginM) && !breaks_load_rules(model, state, placement);
}

std::vector<std::size_t> unsafe_only_slots(const PackingModel& model, const PackingState& state, double close_distance_m) {
  std::vector<std::size_t> out;
  std::vector<Placement> candidates;
  for (std::size_t slot = 0; slot < state.buffer().size(); ++slot) {
    generate_candidates(model, state, state.buffer()[slot].object, candidates);
    if (!candidates.empty() && std::none_of(candidates.begin(), candidates.end(), [&](const Placement& p) {
          return is_safe_placement(model, state, p, close_distance_m);
        })) {
      out.push_back(slot);
    }
  }
  return out;
}

HardSafetyPolicy::HardSafetyPolicy(std::unique_ptr<Policy> inner, const SafetyOptions& options, std::unique_ptr<Simulator> predictor)
    : inner_(std::move(inner)), options_(options), predictor_(std::move(predictor)) {
  if (!inner_) throw_usage("hard safety: no policy to wrap");
  options_.validate();
  ranked_.resize(static_cast<std::size_t>(options_.lookahead_depth));
  // Every level is used while the levels above it hold references into states_: it must
  // never reallocate.
  states_.reserve(static_cast<std::size_t>(options_.lookahead_depth));
}

std::string HardSafetyPolicy::name() const { return inner_->name(); }

void HardSafetyPolicy::reset(const PackingModel& model, const PackingState& state) {
  inner_->reset(model, state);
  if (predictor_) predictor_->reset(model, state);
  witnesses_.clear();
}

namespace {
int close_avoidance_pairs(const PackingModel& model, const PackingState& state, double distance_m) {
  int pairs = 0;
  for (const auto& pair : close_pairs(model, state.placed(), distance_m)) pairs += pair.avoidance_mask != 0 ? 1 : 0;
  return pairs;
}
}  // namespace

bool HardSafetyPolicy::settles_safely(const PackingModel& model, const PackingState& state, const ScoredChoice& choice, int pairs_now) {
  if (predicted_.empty()) predicted_.push_back(state);
  predictor_->predict(model, state, choice.placement, predicted_.front());
  return close_avoidance_pairs(model, predicted_.front(), options_.planning_distance_m() + kSafetyMarginM) <= pairs_now;
}

void HardSafetyPolicy::rank(const PackingModel& model, const PackingState& state, std::size_t count, const ChoiceFilter& admissible,
                            std::vector<ScoredChoice>& out) {
  inner_->rank(model, state, count,
               [&](std::size_t slot, const Placement& placement) {
                 return admissible(slot, placement) && is_safe_placement(model, state, placement, options_.planning_distance_m());
               },
               out);
}

int HardSafetyPolicy::objects_with_safe_place(const PackingModel& model, const PackingState& state) {
  const double distance = options_.planning_distance_m();
  int count = 0;
  for (const auto& entry : state.buffer()) {
    // The safe place found last time for this object, in any state of the search, if it is
    // still valid and safe here: most placements leave most objects' safe places alone, and
    // this skips the candidate search for them.
    auto witness = std::find_if(witnesses_.begin(), witnesses_.end(), [&](const auto& w) { return w.first == entry.serial; });
    if (witness != witnesses_.end() && state.is_valid(model, witness->second) &&
        is_safe_placement(model, state, witness->second, distance)) {
      ++count;
      continue;
    }
    generate_candidates(model, state, entry.object, candidates_);
    const auto safe = std::find_if(candidates_.begin(), candidates_.end(),
                                   [&](const Placement& p) { return is_safe_placement(model, state, p, distance); });
    if (safe == candidates_.end()) continue;
    ++count;
    if (witness != witnesses_.end()) {
      witness->second = *safe;
    } else {
      witnesses_.emplace_back(entry.serial, *safe);
    }
  }
  return count;
}

// `state` is reached after a placement at search level `level` (0: the decision's); `plies`
// placements are left to rate, this one's outcome included.
int HardSafetyPolicy::rate(const PackingModel& model, const PackingState& state, int plies, std::size_t level) {
  const int safe_objects = objects_with_safe_place(model, state);
  if (plies <= 1 || safe_objects == 0) return safe_objects;
  auto& ranked = ranked_[level];
  rank(model, state, static_cast<std::size_t>(options_.lookahead_width), admit_all(), ranked);
  int best = 0;
  for (const auto& choice : ranked) {
    PackingState& next = scratch_state(level, state);
    next.apply(model, choice.placement);
    next.remove_from_buffer(choice.buffer_slot);
    best = std::max(best, rate(model, next, plies - 1, level + 1));
  }
  return safe_objects + best;
}

PackingState& HardSafetyPolicy::scratch_state(std::size_t level, const PackingState& from) {
  // Assigning into a kept state reuses its vectors' memory, so the search allocates only while
  // its states grow.
  if (states_.size() <= level) {
    if (level >= states_.capacity()) throw_internal("hard safety: search level " + std::to_string(level) + " beyond its depth");
    states_.push_back(from);
  } else {
    states_[level] = from;
  }
  return states_[level];
}

Decision HardSafetyPolicy::decide(const PackingModel& model, const PackingState& state) {
  std::erase_if(witnesses_, [&](const auto& w) {
    return std::none_of(state.buffer().begin(), state.buffer().end(), [&](const BufferEntry& e) { return e.serial == w.first; });
  });
  const std::size_t width = options_.lookahead_depth == 1 ? 1 : static_cast<std::size_t>(options_.lookahead_width);
  auto& root = ranked_[0];
  rank(model, state, predictor_ ? std::max(width, kPredictedChoices) : width, admit_all(), root);
  Decision decision;
  if (root.empty()) return decision;
  // The searched choices by rating, ties in the method's order; then, for the predictor, the
  // method's further safe choices in its order.
  std::vector<std::pair<int, std::size_t>> order;
  const std::size_t searched = std::min(width, root.size());
  for (std::size_t i = 0; i < searched; ++i) {
    int rating = 0;
    if (searched > 1) {
      PackingState& next = scratch_state(0, state);
      next.apply(model, root[i].placement);
      next.remove_from_buffer(root[i].buffer_slot);
      rating = rate(model, next, options_.lookahead_depth - 1, 1);
    }
    order.emplace_back(-rating, i);
  }
  std::stable_sort(order.begin(), order.end());
  for (std::size_t i = searched; i < root.size(); ++i) order.emplace_back(0, i);
  std::size_t chosen = root.size();
  if (!predictor_) {
    chosen = order.front().second;
  } else {
    const int pairs_now = close_avoidance_pairs(model, state, options_.planning_distance_m() + kSafetyMarginM);
    for (const auto& [rating, i] : order) {
      if (settles_safely(model, state, root[i], pairs_now)) {
        chosen = i;
        break;
      }
    }
    if (chosen == root.size()) {
      // The method's best choices may all be one object's: try each buffered object's own best.
      for (std::size_t slot = 0; slot < state.buffer().size() && chosen == root.size(); ++slot) {
        rank(model, state, 2, [slot](std::size_t s, const Placement&) { return s == slot; }, own_);
        for (const auto& choice : own_) {
          if (std::find(root.begin(), root.end(), choice) != root.end() || !settles_safely(model, state, choice, pairs_now)) continue;
          root.push_back(choice);
          chosen = root.size() - 1;
          break;
        }
      }
    }
    if (chosen == root.size()) return decision;  // nothing settles safely: the buffer is put aside
  }
  decision.status = DecisionStatus::kPlace;
  decision.buffer_slot = root[chosen].buffer_slot;
  decision.placement = root[chosen].placement;
  return decision;
}

}  // namespace opapack::packing

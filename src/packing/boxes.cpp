#include "opapack/packing/boxes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "opapack/core/error.hpp"
#include "opapack/packing/metrics.hpp"

namespace opapack::packing {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

struct Box {
  std::unique_ptr<Policy> policy;
  std::unique_ptr<Simulator> simulator;
  EpisodeResult result;
};

// Min-cost assignment of every row to a distinct column (rows <= cols), by the Hungarian
// algorithm with potentials (O(rows^2 cols)). cost is row-major.
std::vector<int> min_cost_rows(const std::vector<double>& cost, std::size_t rows, std::size_t cols) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0.0), v(cols + 1, 0.0);
  std::vector<std::size_t> owner(cols + 1, 0), way(cols + 1, 0);  // owner[j]: row (1-based) of column j
  for (std::size_t i = 1; i <= rows; ++i) {
    owner[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(cols + 1, inf);
    std::vector<char> used(cols + 1, 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = owner[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= cols; ++j) {
        if (used[j]) continue;
        const double current = cost[(i0 - 1) * cols + (j - 1)] - u[i0] - v[j];
        if (current < minv[j]) {
          minv[j] = current;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= cols; ++j) {
        if (used[j]) {
          u[owner[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (owner[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      owner[j0] = owner[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> out(rows, -1);
  for (std::size_t j = 1; j <= cols; ++j) {
    if (owner[j] != 0) out[owner[j] - 1] = static_cast<int>(j - 1);
  }
  return out;
}

}  // namespace

std::vector<int> max_score_assignment(const std::vector<double>& scores, std::size_t rows, std::size_t cols) {
  if (scores.size() != rows * cols) throw_internal("max_score_assignment: " + std::to_string(scores.size()) + " scores for a " +
                                                   std::to_string(rows) + " x " + std::to_string(cols) + " matrix");
  std::vector<int> out(rows, -1);
  if (rows == 0 || cols == 0) return out;
  // Forbidden pairs cost more than any assignment of allowed ones, so they are taken only where
  // nothing else is left, and dropped afterwards.
  double span = 1;
  for (const double s : scores) {
    if (std::isfinite(s)) span = std::max(span, std::abs(s));
  }
  const double forbidden = 4 * span * static_cast<double>(rows + cols) + 1;
  const bool transpose = rows > cols;
  const std::size_t r = transpose ? cols : rows, c = transpose ? rows : cols;
  std::vector<double> cost(r * c);
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < cols; ++j) {
      const double s = scores[i * cols + j];
      (transpose ? cost[j * c + i] : cost[i * c + j]) = std::isfinite(s) ? -s : forbidden;
    }
  }
  const auto assigned = min_cost_rows(cost, r, c);
  for (std::size_t a = 0; a < r; ++a) {
    if (assigned[a] < 0) continue;
    const std::size_t row = transpose ? static_cast<std::size_t>(assigned[a]) : a;
    const std::size_t col = transpose ? a : static_cast<std::size_t>(assigned[a]);
    if (std::isfinite(scores[row * cols + col])) out[row] = static_cast<int>(col);
  }
  return out;
}

BoxesResult run_boxes(const PackingModel& model, const std::vector<std::size_t>& sequence, const PolicyFactory& make_policy,
                      const SimulatorFactory& make_simulator, const BoxesConfig& config) {
  if (config.buffer_size == 0) throw_usage("boxes: the buffer must hold at least one object");
  if (config.max_boxes == 0 && !config.open_when_needed) throw_usage("boxes: at least one box");
  BoxesResult out;
  out.sequence = sequence;
  std::vector<Box> boxes;
  // The shared buffer, refilled from the sequence; serials are unique over the whole packing so
  // that every box's policy can key its caches on them.
  std::vector<BufferEntry> buffer;
  std::size_t next = 0;
  std::uint64_t serial = 0;
  const auto refill = [&] {
    while (buffer.size() < config.buffer_size && next < sequence.size()) buffer.push_back({sequence[next++], serial++});
  };
  refill();
  const auto open_box = [&] {
    Box box{make_policy(), make_simulator(), EpisodeResult{PackingState(model, {}, config.buffer_size), {}, {}, {}, 0, 0, std::nullopt, false}};
    box.result.final_state.set_buffer(buffer);
    box.policy->reset(model, box.result.final_state);
    box.simulator->reset(model, box.result.final_state);
    boxes.push_back(std::move(box));
  };
  std::vector<ScoredChoice> ranked;
  std::vector<double> scores;
  std::vector<ScoredChoice> best_of;  // [slot * boxes + box]
  while (!buffer.empty()) {
    if (boxes.empty()) open_box();
    for (auto& box : boxes) box.result.final_state.set_buffer(buffer);
    std::size_t chosen_box = boxes.size();
    Decision decision;
    if (config.assignment == BoxAssignment::kFirstBox || boxes.size() == 1) {
      for (std::size_t b = 0; b < boxes.size() && chosen_box == boxes.size(); ++b) {
        auto& box = boxes[b];
        const auto start = Clock::now();
        decision = box.policy->decide(model, box.result.final_state);
        box.result.decision_ms.push_back(ms_since(start));
        if (decision.status == DecisionStatus::kPlace) chosen_box = b;
      }
    } else {
      const std::size_t slots = buffer.size(), n = boxes.size();
      scores.assign(slots * n, -std::numeric_limits<double>::infinity());
      best_of.assign(slots * n, ScoredChoice{});
      for (std::size_t b = 0; b < n; ++b) {
        auto& box = boxes[b];
        const auto start = Clock::now();
        // Enough choices that most objects' best appear; a ranking lists each object's best
        // choice before its others.
        box.policy->rank(model, box.result.final_state, 4 * slots, admit_all(), ranked);
        box.result.decision_ms.push_back(ms_since(start));
        for (const auto& c : ranked) {
          double& s = scores[c.buffer_slot * n + b];
          if (std::isfinite(s)) continue;
          s = c.score;
          best_of[c.buffer_slot * n + b] = c;
        }
      }
      const auto assignment = max_score_assignment(scores, slots, n);
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t slot = 0; slot < slots; ++slot) {
        if (assignment[slot] < 0) continue;
        const auto b = static_cast<std::size_t>(assignment[slot]);
        if (scores[slot * n + b] > best) {
          best = scores[slot * n + b];
          chosen_box = b;
          decision = {DecisionStatus::kPlace, slot, best_of[slot * n + b].placement};
        }
      }
    }
    if (chosen_box == boxes.size()) {
      // No open box has a placement for any buffered object: open another if allowed, unless the
      // newest box is still empty (then nothing fits even in an empty box).
      const bool newest_empty = boxes.back().result.final_state.placed().empty();
      if (!newest_empty && (config.open_when_needed || boxes.size() < config.max_boxes)) {
        open_box();
        continue;
      }
      for (auto& box : boxes) box.result.ended_by_no_fit = true;
      break;
    }
    Box& box = boxes[chosen_box];
    execute_placement(model, decision, *box.policy, *box.simulator, box.result);  // its state shows the shared buffer
    buffer.erase(buffer.begin() + static_cast<std::ptrdiff_t>(decision.buffer_slot));
    refill();
  }
  for (auto& box : boxes) {
    box.result.final_state.set_buffer(buffer);
    box.result.contact_load_kg = box.simulator->contact_loads(model, box.result.final_state);
    out.boxes.push_back(std::move(box.result));
  }
  for (const auto& entry : buffer) out.left_in_buffer.push_back(entry.object);
  out.not_reached = sequence.size() - next;
  return out;
}

SequenceMetrics compute_box_metrics(const PackingModel& model, const BoxesResult& result, const MetricsConfig& config) {
  SequenceMetrics m;
  m.sequence_length = static_cast<int>(result.sequence.size());
  m.boxes_used = static_cast<int>(result.boxes.size());
  double fragile_load = 0, fragile_contact = 0, decision_total = 0, settle_total = 0, closed = 0;
  bool contact = false;
  std::size_t placements = 0;
  for (std::size_t b = 0; b < result.boxes.size(); ++b) {
    const SequenceMetrics box = compute_metrics(model, result.boxes[b], config);
    m.compactness += box.compactness;
    if (b + 1 < result.boxes.size()) closed += box.compactness;
    m.objects_packed += box.objects_packed;
    m.close_pairs += box.close_pairs;
    m.close_avoidance_pairs += box.close_avoidance_pairs;
    if (m.close_pairs_by_rule.size() < box.close_pairs_by_rule.size()) m.close_pairs_by_rule.resize(box.close_pairs_by_rule.size(), 0);
    for (std::size_t r = 0; r < box.close_pairs_by_rule.size(); ++r) m.close_pairs_by_rule[r] += box.close_pairs_by_rule[r];
    m.avoidance_ok = m.avoidance_ok && box.avoidance_ok;
    m.fragile_packed += box.fragile_packed;
    if (box.fragile_packed > 0) {
      fragile_load += box.pressure_fragile_kg * box.fragile_packed;
      if (!std::isnan(box.pressure_fragile_contact_kg)) {
        contact = true;
        fragile_contact += box.pressure_fragile_contact_kg * box.fragile_packed;
      }
    }
    m.max_load_fragile_kg = std::max(m.max_load_fragile_kg, box.max_load_fragile_kg);
    for (const double t : result.boxes[b].decision_ms) decision_total += t;
    placements += result.boxes[b].placements.size();
    settle_total += box.settle_ms * box.settles;
    m.settles += box.settles;
    m.fallen += box.fallen;
    m.moved += box.moved;
    m.boxes.push_back({box.compactness, box.objects_packed, box.close_avoidance_pairs, box.avoidance_ok, box.pressure_fragile_kg});
  }
  if (!result.boxes.empty()) m.compactness /= static_cast<double>(result.boxes.size());
  if (result.boxes.size() > 1) m.compactness_closed = closed / static_cast<double>(result.boxes.size() - 1);
  if (m.fragile_packed > 0) {
    m.pressure_fragile_kg = fragile_load / m.fragile_packed;
    if (contact) m.pressure_fragile_contact_kg = fragile_contact / m.fragile_packed;
  }
  // One decision step per placement plus the last, failed one; every open box worked in it.
  m.decisions = static_cast<int>(placements) + 1;
  m.decision_ms = decision_total / m.decisions;
  if (m.settles > 0) m.settle_ms = settle_total / m.settles;
  return m;
}

}  // namespace opapack::packing

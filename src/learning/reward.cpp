#include "opapack/learning/reward.hpp"

#include <algorithm>

#include "opapack/core/error.hpp"
#include "opapack/packing/metrics.hpp"

namespace opapack::learning {

namespace {
constexpr double kWaterDensityKgM3 = 1000.0;
}

void AvoidancePairs::reset() {
  poses_.clear();
  inside_.clear();
  pairs_.clear();
}

bool AvoidancePairs::update(const packing::PackingModel& model, const std::vector<packing::PlacedObject>& placed,
                            double close_distance_m) {
  changed_.clear();
  for (std::size_t i = 0; i < placed.size(); ++i) {
    if (i >= poses_.size() || !(placed[i].pose.matrix() == poses_[i].matrix()) || placed[i].inside != inside_[i]) changed_.push_back(i);
  }
  poses_.resize(placed.size());
  inside_.resize(placed.size());
  for (const std::size_t i : changed_) {
    poses_[i] = placed[i].pose;
    inside_[i] = placed[i].inside;
  }
  if (changed_.empty()) return false;
  previous_ = pairs_;
  const auto is_changed = [&](std::size_t i) { return std::binary_search(changed_.begin(), changed_.end(), i); };
  std::erase_if(pairs_, [&](const auto& pair) { return is_changed(pair.first) || is_changed(pair.second); });
  for (const std::size_t i : changed_) {
    if (!placed[i].inside) continue;
    for (std::size_t j = 0; j < placed.size(); ++j) {
      if (j == i || !placed[j].inside || (is_changed(j) && j < i)) continue;  // a changed pair is tested once
      if (!model.must_avoid(placed[i].placement.object, placed[j].placement.object)) continue;
      if (packing::object_distance(model, placed[i], placed[j], close_distance_m) <= close_distance_m) {
        pairs_.emplace_back(std::min(i, j), std::max(i, j));
      }
    }
  }
  std::sort(pairs_.begin(), pairs_.end());
  return std::any_of(pairs_.begin(), pairs_.end(),
                     [&](const auto& pair) { return !std::binary_search(previous_.begin(), previous_.end(), pair); });
}

StepReward step_reward(const packing::PackingModel& model, const std::vector<packing::PlacedObject>& placed, std::size_t b,
                       AvoidancePairs& pairs, const RewardConfig& reward, const packing::MetricsConfig& metrics) {
  if (b >= placed.size()) throw_internal("step_reward: object " + std::to_string(b) + " is not placed");
  StepReward out;
  out.avoidance_broken = pairs.update(model, placed, metrics.close_distance_m);
  if (out.avoidance_broken) out.avoidance = reward.beta;
  if (!placed[b].inside) return out;
  const packing::ObjectModel& object = model.object(placed[b].placement.object);
  const double container = model.config().volume_m3();
  out.compactness = reward.theta * object.volume_m3 / container;

  if (reward.lambda != 0.0) {
    const auto graph = packing::scene_support_graph(model, placed, metrics.contact_tolerance_m);
    for (const int receiver : packing::load_receivers(graph, static_cast<int>(b))) {
      const auto& r = placed[static_cast<std::size_t>(receiver)];
      if (r.inside && model.object(r.placement.object).object->properties.fragile) ++out.fragile_loaded;
    }
    const double w_b = object.weight_kg / (container * kWaterDensityKgM3);
    out.fragility = reward.lambda * out.fragile_loaded * w_b;
  }
  return out;
}

}  // namespace opapack::learning

#include "opapack/learning/reward.hpp"

#include "opapack/core/error.hpp"
#include "opapack/packing/metrics.hpp"

namespace opapack::learning {

namespace {
constexpr double kWaterDensityKgM3 = 1000.0;
}

StepReward step_reward(const packing::PackingModel& model, const std::vector<packing::PlacedObject>& placed, std::size_t b,
                       const std::optional<packing::SettledScene>& settled, const RewardConfig& reward,
                       const packing::MetricsConfig& metrics) {
  if (b >= placed.size()) throw_internal("step_reward: object " + std::to_string(b) + " is not placed");
  StepReward out;
  if (!placed[b].inside) return out;
  const packing::ObjectModel& object = model.object(placed[b].placement.object);
  const double container = model.config().volume_m3();
  out.compactness = reward.theta * object.volume_m3 / container;

  if (reward.lambda != 0.0) {
    const auto graph = packing::final_support_graph(model, placed, settled, metrics.contact_tolerance_m);
    for (const int receiver : packing::load_receivers(graph, static_cast<int>(b))) {
      const auto& r = placed[static_cast<std::size_t>(receiver)];
      if (r.inside && model.object(r.placement.object).object->properties.fragile) ++out.fragile_loaded;
    }
    const double w_b = object.weight_kg / (container * kWaterDensityKgM3);
    out.fragility = reward.lambda * out.fragile_loaded * w_b;
  }

  out.close_to_avoided = packing::near_avoided_object(model, placed[b], placed, metrics.close_distance_m, b);
  if (out.close_to_avoided) out.avoidance = reward.beta;
  return out;
}

}  // namespace opapack::learning

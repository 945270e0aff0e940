#include "opapack/learning/config.hpp"

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/named.hpp"

namespace opapack::learning {

const std::vector<LearnedMethod>& learned_methods() {
  static const std::vector<LearnedMethod> methods = [] {
    const NetConfig geometry{false, false};
    const NetConfig with_properties{true, false};
    const NetConfig full{true, true};
    const RewardConfig compactness{10.0, 0.0, 0.0};
    const RewardConfig with_fragility{10.0, 20.0, 0.0};
    const RewardConfig all_terms{};
    return std::vector<LearnedMethod>{
        {"irbpp", "IR-BPP baseline: geometry only, compactness reward", geometry, compactness},
        {"irbpp-rf", "ablation: geometry only, + fragility reward", geometry, with_fragility},
        {"irbpp-rf-ra", "ablation: geometry only, + fragility and avoidance rewards", geometry, all_terms},
        {"opa-prop", "ablation: full reward, + property embedding (no map encoders)", with_properties, all_terms},
        {"opa", "OPA-Net: property embedding, fragility and avoidance maps, full reward", full, all_terms},
    };
  }();
  return methods;
}

const LearnedMethod& learned_method(const std::string& name) { return find_named(learned_methods(), name, "learned method"); }

nlohmann::json to_json(const NetConfig& c) {
  return {{"property_embedding", c.property_embedding}, {"map_encoders", c.map_encoders}, {"points", c.points}, {"hidden", c.hidden}};
}

nlohmann::json to_json(const RewardConfig& c) { return {{"theta", c.theta}, {"lambda", c.lambda}, {"beta", c.beta}}; }

namespace {

template <typename T>
T member(const nlohmann::json& j, const std::string& key, const std::string& source, const std::string& path) {
  const auto& v = json_member(j, key, source, path);
  try {
    return v.get<T>();
  } catch (const nlohmann::json::exception&) {
    throw_input(source, "field '" + path + "." + key + "' has the wrong type: " + v.dump());
  }
}

}  // namespace

NetConfig net_config_from_json(const nlohmann::json& j, const std::string& source) {
  NetConfig c;
  c.property_embedding = member<bool>(j, "property_embedding", source, "net");
  c.map_encoders = member<bool>(j, "map_encoders", source, "net");
  c.points = member<int>(j, "points", source, "net");
  c.hidden = member<int>(j, "hidden", source, "net");
  if (c.points < 1 || c.points > 4096) throw_input(source, "net.points " + std::to_string(c.points) + " is outside 1..4096");
  if (c.hidden < 8 || c.hidden > 4096) throw_input(source, "net.hidden " + std::to_string(c.hidden) + " is outside 8..4096");
  return c;
}

RewardConfig reward_config_from_json(const nlohmann::json& j, const std::string& source) {
  RewardConfig c;
  c.theta = member<double>(j, "theta", source, "reward");
  c.lambda = member<double>(j, "lambda", source, "reward");
  c.beta = member<double>(j, "beta", source, "reward");
  return c;
}

}  // namespace opapack::learning

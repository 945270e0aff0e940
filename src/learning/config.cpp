#include "opapack/learning/config.hpp"

#include <fmt/format.h>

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

int whole_member(const nlohmann::json& j, const std::string& key, int min, int max, const std::string& source, const std::string& path) {
  const auto& v = json_member(j, key, source, path);
  const auto whole = json_whole_number(v, min, max);
  if (!whole) throw_input(source, fmt::format("field '{}.{}' value {} is not a whole number in {}..{}", path, key, v.dump(), min, max));
  return static_cast<int>(*whole);
}

}  // namespace

NetConfig net_config_from_json(const nlohmann::json& j, const std::string& source) {
  NetConfig c;
  c.property_embedding = member<bool>(j, "property_embedding", source, "net");
  c.map_encoders = member<bool>(j, "map_encoders", source, "net");
  c.points = whole_member(j, "points", 1, 4096, source, "net");
  c.hidden = whole_member(j, "hidden", 8, 4096, source, "net");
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

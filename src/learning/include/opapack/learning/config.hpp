#pragma once
/// @file
/// Configuration of the learned policies: which parts of OPA-Net are on, the reward weights,
/// and the named methods (`irbpp`, `opa` and the ablation ladder between them).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace opapack::learning {

/// Which parts of OPA-Net are built. The shape encoder, pose embedding, the H_C encoder and the
/// candidates' geometric features are always on (they are IR-BPP's geometry).
struct NetConfig {
  /// The property embedding: an MLP on [fragile, soft, sharp, density level / 5, volume].
  bool property_embedding = true;
  /// The map encoders: H_G and H_D^b as CNN channels beside H_C, and each candidate's
  /// fragility and avoidance features read from those maps over its footprint.
  bool map_encoders = true;
  int points = 32;   ///< surface points per object for the shape encoder
  int hidden = 64;   ///< width of the object and candidate tokens
  bool operator==(const NetConfig&) const = default;
};

/// The reward of one step for placed object b (docs/learning.md):
/// R = theta V_b / V_container - lambda N_frag(b) w_b - beta A(b).
struct RewardConfig {
  double theta = 10.0;
  double lambda = 20.0;  ///< 0 switches the fragility term off
  double beta = 0.2;     ///< 0 switches the avoidance term off
  bool operator==(const RewardConfig&) const = default;
};

/// A named learned method: a network configuration and the reward it is trained with.
struct LearnedMethod {
  std::string name;
  std::string description;
  NetConfig net;
  RewardConfig reward;
};

/// `irbpp`, `irbpp-rf` (+ fragility reward), `irbpp-rf-ra` (+ avoidance reward), `opa-prop`
/// (+ property embedding), `opa` (+ map encoders): the ablation ladder of Table III, in order.
const std::vector<LearnedMethod>& learned_methods();
/// @throws Error(kUsage) "unknown learned method 'X' (known: ...)".
const LearnedMethod& learned_method(const std::string& name);

nlohmann::json to_json(const NetConfig& config);
nlohmann::json to_json(const RewardConfig& config);
/// @throws Error(kInput) naming `source` and the field for a missing or mistyped field.
NetConfig net_config_from_json(const nlohmann::json& j, const std::string& source);
RewardConfig reward_config_from_json(const nlohmann::json& j, const std::string& source);

}  // namespace opapack::learning

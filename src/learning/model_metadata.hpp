#pragma once
// A model file's metadata, read and checked without LibTorch (internal), so that the fuzz
// target for it builds without LibTorch.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "opapack/learning/config.hpp"
#include "opapack/packing/container.hpp"

namespace opapack::learning {

inline constexpr const char* kModelFormat = "opapack-model";
inline constexpr int kModelFormatVersion = 1;

/// What a model file records about itself, with the fields that loading and the policy use
/// checked once, here.
struct ModelMetadata {
  nlohmann::json json;  ///< everything recorded (method, reward, training run, command, commit, ...)
  NetConfig net;
  int nx = 0;  ///< the network's grid: cells along x (1..1024)
  int ny = 0;  ///< cells along y (1..1024)
  std::string method;                                ///< the recorded method; empty when none is recorded
  std::optional<packing::ContainerConfig> container;  ///< the container trained in, when recorded
  std::optional<double> close_distance_m;            ///< the d_close trained with (m), when recorded
};

/// Parses and checks the metadata text of the model file named `source`.
/// @throws Error(kInput) naming `source`, the field and the value when the text is not JSON, not
/// an opapack model's metadata, of another format version, or has a missing, mistyped or
/// out-of-range field.
ModelMetadata parse_model_metadata(const std::string& text, const std::string& source);

}  // namespace opapack::learning

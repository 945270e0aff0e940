#pragma once
/// @file
/// Learned policies (`irbpp`, `opa`, the ablations) as packing::Policy, loaded from model files.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "opapack/packing/policy.hpp"

namespace opapack::learning {

/// The models directory: opapack::models_dir() ($OPAPACK_MODELS, else share/opapack/models beside
/// the running program or under the install prefix; core/paths.hpp).
std::filesystem::path default_models_dir();
/// `<models_dir>/<method>/model.pt`.
std::filesystem::path model_path(const std::filesystem::path& models_dir, const std::string& method);

/// A model file's metadata: format, method, net and reward configuration, the grid it was
/// trained on, training steps and time, and the command and commit that produced it.
/// @throws Error(kInput) naming the file when it is missing or not an opapack model.
nlohmann::json read_model_metadata(const std::filesystem::path& model_file);

/// The d_close (metres) a learned policy's avoidance features use in a run whose metrics
/// count pairs within `run_close_distance_m`: the larger of that and the d_close the model was
/// trained with (its metadata's `close_distance_m`, when recorded).
double feature_close_distance(std::optional<double> trained_close_distance_m, double run_close_distance_m);

/// The policy of a model file, named `name` in reports. It picks the object with the highest
/// object Q among those that fit, then the candidate placement with the highest placement Q;
/// it masks no placement by rule. Inference runs with one intra-op thread (parallel evaluation
/// runs one policy per worker) in inference mode. Its avoidance features test "within
/// feature_close_distance(metadata, close_distance_m)" (metres; `close_distance_m` is the
/// d_close of the run's metrics): a model trained to keep wider gaps than the metric counts
/// keeps seeing that wider band.
/// With `trained_as` given, the model's recorded method must be it (a method name loads only a
/// model of that method; `name=path` loads any). The policy's reset() refuses a container whose
/// grid differs from the model's: the network's maps are of the grid it was trained on.
/// @throws Error(kInput) naming the file when it is missing, not an opapack model, or of another
/// method than `trained_as`; Error(kUsage) when close_distance_m is not positive and finite, and
/// from reset(), naming both grids, for a container of another grid.
std::unique_ptr<packing::Policy> load_policy(const std::filesystem::path& model_file, const std::string& name,
                                             double close_distance_m = 0.01, const std::string& trained_as = "");

}  // namespace opapack::learning

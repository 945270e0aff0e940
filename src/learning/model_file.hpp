#pragma once
// Saving and loading OPA-Net with its metadata in one LibTorch archive (internal).

#include <filesystem>

#include <nlohmann/json.hpp>

#include "model_metadata.hpp"
#include "opa_net.hpp"

namespace opapack::learning {

/// Writes an archive to `path` through a temporary file and a rename, so a kill never leaves half a file.
/// @throws Error(kOutput) naming the path when it cannot be written.
void save_archive(torch::serialize::OutputArchive& archive, const std::filesystem::path& path);

/// Writes the network and `metadata` (which gets format, version and net) atomically.
/// @throws Error(kOutput) naming the path when it cannot be written.
void save_model(OpaNet& net, nlohmann::json metadata, const std::filesystem::path& path);

struct LoadedModel {
  OpaNet net{nullptr};
  ModelMetadata metadata;
};
/// @throws Error(kInput) naming the file when it is missing, unreadable, not an opapack model,
/// or has metadata that parse_model_metadata refuses.
LoadedModel load_model(const std::filesystem::path& path);

/// Writes a training checkpoint atomically: the online and target networks, the optimiser's
/// state and the run's metadata, in one archive.
/// @throws Error(kOutput) naming the path when it cannot be written.
void save_checkpoint(OpaNet& online, OpaNet& target, torch::optim::Optimizer& optimizer, const nlohmann::json& metadata,
                     const std::filesystem::path& path);

/// A checkpoint opened for resuming: its metadata first, so that the trainer can check that it
/// belongs to this run before any weights are loaded.
class CheckpointReader {
 public:
  /// @throws Error(kInput) naming the file when it is not a checkpoint or its metadata is not JSON.
  explicit CheckpointReader(const std::filesystem::path& path);
  const nlohmann::json& metadata() const { return metadata_; }
  /// Loads the weights and the optimiser's state into networks and an optimiser built like the
  /// checkpoint's. @throws Error(kInput) naming the file when they do not load.
  void load(OpaNet& online, OpaNet& target, torch::optim::Optimizer& optimizer);

 private:
  std::string source_;
  torch::serialize::InputArchive archive_;
  nlohmann::json metadata_;
};

}  // namespace opapack::learning

#pragma once
// Saving and loading OPA-Net with its metadata in one LibTorch archive (internal).

#include <filesystem>

#include <nlohmann/json.hpp>

#include "opa_net.hpp"

namespace opapack::learning {

inline constexpr const char* kModelFormat = "opapack-model";
inline constexpr int kModelFormatVersion = 1;

/// Writes an archive to `path` through a temporary file and a rename, so a kill never leaves half a file.
/// @throws Error(kOutput) naming the path when it cannot be written.
void save_archive(torch::serialize::OutputArchive& archive, const std::filesystem::path& path);

/// Writes the network and `metadata` (which gets format, version and net) atomically.
/// @throws Error(kOutput) naming the path when it cannot be written.
void save_model(OpaNet& net, nlohmann::json metadata, const std::filesystem::path& path);

struct LoadedModel {
  OpaNet net{nullptr};
  nlohmann::json metadata;
};
/// @throws Error(kInput) naming the file when it is missing, unreadable or not an opapack model.
LoadedModel load_model(const std::filesystem::path& path);

}  // namespace opapack::learning

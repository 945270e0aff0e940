#include "model_file.hpp"

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"

namespace opapack::learning {

void save_archive(torch::serialize::OutputArchive& archive, const std::filesystem::path& path) {
  write_file_atomic(path, [&](const std::filesystem::path& temporary) {
    try {
      archive.save_to(temporary.string());
    } catch (const c10::Error& e) {
      throw_output(path.string(), "cannot write: " + std::string(e.what_without_backtrace()).substr(0, 200));
    }
  });
}

void save_model(OpaNet& net, nlohmann::json metadata, const std::filesystem::path& path) {
  metadata["format"] = kModelFormat;
  metadata["format_version"] = kModelFormatVersion;
  metadata["net"] = to_json(net->config());
  metadata["grid"] = {{"nx", net->nx()}, {"ny", net->ny()}};
  torch::serialize::OutputArchive archive;
  net->save(archive);
  archive.write("opapack_metadata", c10::IValue(metadata.dump()));
  save_archive(archive, path);
}

LoadedModel load_model(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) throw_input(path.string(), "no model file here (train one with `opapack train`)");
  torch::serialize::InputArchive archive;
  c10::IValue meta;
  try {
    archive.load_from(path.string());
    if (!archive.try_read("opapack_metadata", meta) || !meta.isString()) throw_input(path.string(), "not an opapack model (no metadata)");
  } catch (const c10::Error& e) {
    throw_input(path.string(), "not an opapack model: " + std::string(e.what_without_backtrace()).substr(0, 200));
  }
  LoadedModel out;
  out.metadata = parse_model_metadata(meta.toStringRef(), path.string());
  out.net = OpaNet(out.metadata.net, out.metadata.nx, out.metadata.ny);
  // LibTorch's load takes the archive's tensors whatever their shapes, so a model from an older
  // layout would only fail deep inside a forward pass: compare against the net built here.
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> expected;
  for (const auto& p : out.net->named_parameters()) expected.emplace_back(p.key(), p.value().sizes().vec());
  try {
    out.net->load(archive);
  } catch (const c10::Error& e) {
    throw_input(path.string(), "model weights do not match its net configuration: " +
                                   std::string(e.what_without_backtrace()).substr(0, 200));
  }
  const auto loaded = out.net->named_parameters();
  for (const auto& [name, sizes] : expected) {
    const auto actual = loaded[name].sizes().vec();
    if (actual != sizes) {
      throw_input(path.string(), "parameter '" + name + "' has shape " + c10::str(c10::IntArrayRef(actual)) + ", this opapack's " +
                                     "net expects " + c10::str(c10::IntArrayRef(sizes)) + " (a model of an older layout: retrain it)");
    }
  }
  out.net->eval();
  return out;
}

void save_checkpoint(OpaNet& online, OpaNet& target, torch::optim::Optimizer& optimizer, const nlohmann::json& metadata,
                     const std::filesystem::path& path) {
  torch::serialize::OutputArchive archive, online_archive, target_archive, optimizer_archive;
  online->save(online_archive);
  target->save(target_archive);
  optimizer.save(optimizer_archive);
  archive.write("online", online_archive);
  archive.write("target", target_archive);
  archive.write("optimizer", optimizer_archive);
  archive.write("opapack_checkpoint", c10::IValue(metadata.dump()));
  save_archive(archive, path);
}

CheckpointReader::CheckpointReader(const std::filesystem::path& path) : source_(path.string()) {
  c10::IValue meta_value;
  try {
    archive_.load_from(source_);
    archive_.read("opapack_checkpoint", meta_value);
  } catch (const c10::Error& e) {
    throw_input(source_, "not a training checkpoint: " + std::string(e.what_without_backtrace()).substr(0, 200));
  }
  if (!meta_value.isString()) throw_input(source_, "not a training checkpoint (its metadata is not text)");
  try {
    metadata_ = nlohmann::json::parse(meta_value.toStringRef());
  } catch (const nlohmann::json::exception& e) {
    throw_input(source_, std::string("checkpoint metadata is not JSON: ") + e.what());
  }
}

void CheckpointReader::load(OpaNet& online, OpaNet& target, torch::optim::Optimizer& optimizer) {
  torch::serialize::InputArchive online_archive, target_archive, optimizer_archive;
  try {
    archive_.read("online", online_archive);
    archive_.read("target", target_archive);
    archive_.read("optimizer", optimizer_archive);
    online->load(online_archive);
    target->load(target_archive);
    optimizer.load(optimizer_archive);
  } catch (const c10::Error& e) {
    throw_input(source_, "checkpoint weights do not load: " + std::string(e.what_without_backtrace()).substr(0, 200));
  }
}

}  // namespace opapack::learning

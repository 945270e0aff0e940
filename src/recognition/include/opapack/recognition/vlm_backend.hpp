#pragma once
/// @file
/// The vision-language-model backend: asks any OpenAI-compatible chat-completions endpoint to
/// label an object, with the paper's prompt structure (the property definitions, the nearest
/// labelled examples, the object, materials-first reasoning), and validates the JSON answer
/// against the schema. Answers are cached on disk by a hash of the model and the prompt.

#include <filesystem>
#include <string>
#include <vector>

#include "opapack/recognition/recognizer.hpp"

namespace opapack::recognition {

struct VlmConfig {
  std::string endpoint;                     ///< base URL, e.g. http://127.0.0.1:8000/v1 (POSTs <endpoint>/chat/completions)
  std::string model;                        ///< model name sent with every request
  std::string api_key_env = "OPENAI_API_KEY";  ///< environment variable holding the key (never logged); may be unset
  double timeout_s = 30;                    ///< per request
  int retries = 2;                          ///< extra attempts after a timeout, a connection error or an HTTP 5xx
  std::filesystem::path cache_dir;          ///< answers cached here; empty: no cache
  /// @throws Error(kUsage) naming the field and value when the endpoint or model is empty, the
  /// endpoint is not http(s), or the timeout or retries are out of range.
  void validate() const;
};

class VlmRecognizer final : public Recognizer {
 public:
  /// `examples` are the labelled objects the prompt shows (the 3 nearest by name). Calls
  /// load_lexicon(), as the prompt carries the offline chain's reading of the name.
  /// @throws Error(kUsage) as VlmConfig::validate() does; Error(kInput) for a malformed lexicon.
  VlmRecognizer(VlmConfig config, std::vector<LabelledExample> examples);

  /// @throws Error(kInput) "VLM answer for '<name>': ..." on a malformed or partial answer, and
  /// Error(kOutput) naming the endpoint when every attempt failed (status or timeout).
  Recognition recognize(const ObjectDescription& object) const override;

  /// The chat messages sent for an object (for tests and --explain).
  std::string prompt(const ObjectDescription& object) const;

 private:
  VlmConfig config_;
  std::vector<LabelledExample> examples_;
};

/// Parses and validates a model's answer (the message content: a JSON object with
/// outer_material, inner_material, the 9 properties and optionally reasoning).
/// @throws Error(kInput) "VLM answer for '<name>': <what is wrong>".
Recognition parse_vlm_answer(const std::string& content, const std::string& name);

}  // namespace opapack::recognition

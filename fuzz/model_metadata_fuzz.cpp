// A model file's metadata: the JSON text that a model archive carries beside its weights.
#include "fuzz_support.hpp"
#include "model_metadata.hpp"
#include "opapack/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)opapack::learning::parse_model_metadata(opapack::fuzz::as_text(data, size), "model.pt");
  } catch (const opapack::Error&) {
  }
  return 0;
}

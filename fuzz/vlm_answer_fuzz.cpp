// A VLM's answer: the message content it returns for one object.
#include "fuzz_support.hpp"
#include "opapack/core/error.hpp"
#include "opapack/recognition/vlm_backend.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)opapack::recognition::parse_vlm_answer(opapack::fuzz::as_text(data, size), "mug");
  } catch (const opapack::Error&) {
  }
  return 0;
}

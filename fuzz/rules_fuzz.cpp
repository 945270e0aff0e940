// The rules file (--rules).
#include "fuzz_support.hpp"
#include "opapack/core/error.hpp"
#include "opapack/packing/rules.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = opapack::fuzz::write_input(data, size, "rules.json");
  try {
    (void)opapack::packing::load_rules(file);
  } catch (const opapack::Error&) {
  }
  return 0;
}

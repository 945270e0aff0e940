// The CSV reader and its typed accessors.
#include "fuzz_support.hpp"
#include "opapack/core/csv.hpp"
#include "opapack/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto table = opapack::CsvTable::parse(opapack::fuzz::as_text(data, size), "fuzz.csv");
    for (const auto& row : table.rows()) {
      for (const auto& column : table.header()) {
        try {
          (void)row.number(column);
        } catch (const opapack::Error&) {
        }
        try {
          (void)row.integer(column, -5, 5);
        } catch (const opapack::Error&) {
        }
        try {
          (void)row.boolean(column);
        } catch (const opapack::Error&) {
        }
      }
    }
  } catch (const opapack::Error&) {
  }
  return 0;
}

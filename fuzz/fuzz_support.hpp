#pragma once
// Helpers for the libFuzzer targets: each target feeds one parser and lets only opapack::Error,
// the documented outcome of bad input, pass; anything else escaping (a std::exception, a crash,
// a sanitizer report) is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace opapack::fuzz {

inline std::string as_text(const std::uint8_t* data, std::size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

// A file of the input's bytes for parsers that read paths, private to this process.
inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const auto folder = std::filesystem::temp_directory_path() / ("opapack-fuzz-" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  const auto path = folder / name;
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace opapack::fuzz

#include "opapack/core/error.hpp"

namespace opapack {

int exit_code(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::kUsage: return 2;
    case ErrorKind::kInput: return 3;
    case ErrorKind::kOutput: return 4;
    case ErrorKind::kUnavailable: return 5;
    case ErrorKind::kInternal: return 1;
  }
  return 1;
}

void throw_usage(const std::string& message) { throw Error(ErrorKind::kUsage, message); }

void throw_input(const std::string& source, const std::string& message) {
  throw Error(ErrorKind::kInput, source.empty() ? message : source + ": " + message);
}

void throw_output(const std::string& path, const std::string& message) {
  throw Error(ErrorKind::kOutput, path + ": " + message);
}

void throw_unavailable(const std::string& endpoint, const std::string& message) {
  throw Error(ErrorKind::kUnavailable, endpoint + ": " + message);
}

void throw_internal(const std::string& message) {
  throw Error(ErrorKind::kInternal, "internal error: " + message);
}

}  // namespace opapack

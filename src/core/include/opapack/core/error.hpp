#pragma once
/// @file
/// Error types. Exceptions are for bad input and broken invariants; expected outcomes
/// ("no placement fits") are status values in the APIs that produce them.

#include <stdexcept>
#include <string>

namespace opapack {

/// What kind of failure an Error reports. Each maps to one process exit code (see exit_code()).
enum class ErrorKind {
  kUsage,     ///< a bad option, an unknown method or subset: exit 2
  kInput,     ///< a bad input file or value (mesh, CSV, JSON, config): exit 3
  kOutput,    ///< an output could not be written: exit 4
  kUnavailable,  ///< a remote service opapack was told to use (the VLM endpoint) did not answer or refused: exit 5
  kInternal,  ///< a broken invariant inside opapack: exit 1
};

/// The one exception type opapack throws. what() is a single line that names the file, field
/// and value at fault where there is one.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

/// Process exit code for an error kind: usage 2, input 3, output 4, unavailable 5, internal 1.
/// Success is 0.
int exit_code(ErrorKind kind) noexcept;

/// Throws Error(kUsage, message).
[[noreturn]] void throw_usage(const std::string& message);
/// Throws Error(kInput, "<source>: <message>"); source is a file path (with ":line" if known).
[[noreturn]] void throw_input(const std::string& source, const std::string& message);
/// Throws Error(kOutput, "<path>: <message>").
[[noreturn]] void throw_output(const std::string& path, const std::string& message);
/// Throws Error(kUnavailable, "<endpoint>: <message>").
[[noreturn]] void throw_unavailable(const std::string& endpoint, const std::string& message);
/// Throws Error(kInternal, message).
[[noreturn]] void throw_internal(const std::string& message);

}  // namespace opapack

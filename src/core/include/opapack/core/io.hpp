#pragma once
/// @file
/// File helpers. Every output of opapack is written by write_file_atomic, so that a failed run
/// never leaves a half-written file in place of one the user already had, and the same rules
/// hold for every output (docs/cli.md, "Outputs"):
///  - a new path or a regular file is written to a temporary file beside it, which then replaces
///    it (the old file keeps its permissions); parent folders are created;
///  - a symbolic link is followed, so its target is written and the link stays;
///  - a special file (a FIFO, a device such as /dev/stdout or /dev/null) is written into directly,
///    never replaced;
///  - a folder is refused;
///  - `-` is standard output (the content is written whole, after it is complete).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "opapack/core/error.hpp"

namespace opapack {

/// Reads a whole file. @throws Error(kInput) naming the path when it cannot be read.
std::string read_text_file(const std::filesystem::path& path);
/// Parses a JSON file. @throws Error(kInput) naming the path and the parser's position.
nlohmann::json read_json_file(const std::filesystem::path& path);
/// Writes an output by the rules above: `write` is handed a temporary path (unique to the call,
/// with the target's extension, for writers that pick a format by it) and must create the file
/// there; Error exceptions from it pass through, with the temporary file removed.
/// @throws Error(kOutput) naming `path` when it is a folder, its folder cannot be created,
///         `write` left no file, or the result cannot be put in place.
void write_file_atomic(const std::filesystem::path& path, const std::function<void(const std::filesystem::path& temporary)>& write);
/// Writes `content` to `path` by write_file_atomic.
/// @throws Error(kOutput) naming the path when it cannot be written.
void write_text_file_atomic(const std::filesystem::path& path, const std::string& content);
/// Writes JSON with 2-space indentation, atomically.
void write_json_file(const std::filesystem::path& path, const nlohmann::json& value);

/// Runs `parse` and turns a nlohmann::json exception it lets out (a value of the wrong type, a
/// missing key, an index out of range) into Error(kInput) naming `source`: the last line of
/// defence of a parser that checks its fields itself, so that no JSON input ever ends as an
/// internal error.
template <class Parse>
auto json_input_errors(const std::string& source, Parse&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const nlohmann::json::exception& e) {
    throw_input(source, std::string("malformed JSON content: ") + e.what());
  }
}

/// The whole number that a JSON value holds when it is one within [min, max]; nullopt for any
/// other value (a fraction, a string, a number out of range), so that no huge number is ever
/// narrowed into range.
std::optional<std::int64_t> json_whole_number(const nlohmann::json& value, std::int64_t min, std::int64_t max);

/// A JSON value's member, with errors that name the file and the JSON path ("objects[3].name").
/// @throws Error(kInput) when the member is missing or of the wrong type.
const nlohmann::json& json_member(const nlohmann::json& object, const std::string& key,
                                  const std::string& source, const std::string& path);

}  // namespace opapack

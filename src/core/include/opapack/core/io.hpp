#pragma once
/// @file
/// File helpers. Writes are atomic (a temporary file beside the target, then a rename), so a
/// failed run never leaves a half-written file in place of one the user already had.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace opapack {

/// Reads a whole file. @throws Error(kInput) naming the path when it cannot be read.
std::string read_text_file(const std::filesystem::path& path);
/// Parses a JSON file. @throws Error(kInput) naming the path and the parser's position.
nlohmann::json read_json_file(const std::filesystem::path& path);
/// Writes `content` to `path` atomically, creating parent folders.
/// @throws Error(kOutput) naming the path when it cannot be written.
void write_text_file_atomic(const std::filesystem::path& path, const std::string& content);
/// Writes JSON with 2-space indentation, atomically.
void write_json_file(const std::filesystem::path& path, const nlohmann::json& value);

/// A JSON value's member, with errors that name the file and the JSON path ("objects[3].name").
/// @throws Error(kInput) when the member is missing or of the wrong type.
const nlohmann::json& json_member(const nlohmann::json& object, const std::string& key,
                                  const std::string& source, const std::string& path);

}  // namespace opapack

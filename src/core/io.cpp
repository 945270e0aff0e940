#include "opapack/core/io.hpp"

#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include "opapack/core/error.hpp"

namespace opapack {

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input(path.string(), "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw_input(path.string(), "read failed");
  return text.str();
}

nlohmann::json read_json_file(const std::filesystem::path& path) {
  const std::string text = read_text_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw_input(path.string(), std::string("invalid JSON: ") + e.what());
  }
}

void write_text_file_atomic(const std::filesystem::path& path, const std::string& content) {
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) throw_output(path.string(), "cannot create folder: " + ec.message());
  }
  if (std::filesystem::is_directory(path)) throw_output(path.string(), "is a folder, not a file");
  const std::filesystem::path temporary =
      path.string() + ".tmp." + std::to_string(static_cast<long>(getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw_output(path.string(), "cannot open for writing");
    out << content;
    out.flush();
    if (!out) {
      std::filesystem::remove(temporary, ec);
      throw_output(path.string(), "write failed");
    }
  }
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    throw_output(path.string(), "cannot replace file");
  }
}

void write_json_file(const std::filesystem::path& path, const nlohmann::json& value) {
  write_text_file_atomic(path, value.dump(2) + "\n");
}

const nlohmann::json& json_member(const nlohmann::json& object, const std::string& key,
                                  const std::string& source, const std::string& path) {
  if (!object.is_object()) throw_input(source, "'" + path + "' is not a JSON object");
  const auto it = object.find(key);
  if (it == object.end()) {
    throw_input(source, "missing field '" + (path.empty() ? key : path + "." + key) + "'");
  }
  return *it;
}

}  // namespace opapack

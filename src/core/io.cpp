#include "opapack/core/io.hpp"

#include <atomic>
#include <fstream>
#include <iostream>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include <fmt/format.h>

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
  } catch (const nlohmann::json::exception& e) {  // a syntax error, or a number past double's range
    throw_input(path.string(), std::string("invalid JSON: ") + e.what());
  }
}

namespace {

namespace fs = std::filesystem;

// Follows a chain of symbolic links to the file it ends at (which may not exist yet).
fs::path resolve_links(const fs::path& path) {
  fs::path target = path;
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(target, ec))) return target;
    const fs::path link = fs::read_symlink(target, ec);
    if (ec) throw_output(path.string(), "cannot read the symbolic link: " + ec.message());
    target = link.is_absolute() ? link : target.parent_path() / link;
  }
  throw_output(path.string(), "too many levels of symbolic links");
}

// A name beside `target` that no other call, thread or process uses.
fs::path temporary_beside(const fs::path& target) {
  static std::atomic<unsigned long> counter{0};
  return target.parent_path() /
         fmt::format(".{}.tmp-{}-{}{}", target.stem().string(), static_cast<long>(getpid()), counter++, target.extension().string());
}

// Copies a finished temporary file into a stream (a special file, standard output).
void copy_into(const fs::path& from, std::ostream& out, const std::string& named) {
  std::ifstream in(from, std::ios::binary);
  if (!in || !out) throw_output(named, "cannot open for writing");
  if (in.peek() != std::ifstream::traits_type::eof()) out << in.rdbuf();  // inserting nothing would set failbit
  out.flush();
  if (!out) throw_output(named, "write failed");
}

}  // namespace

void write_file_atomic(const fs::path& path, const std::function<void(const fs::path& temporary)>& write) {
  const bool to_stdout = path == "-";
  const fs::path target = to_stdout ? fs::path() : resolve_links(path);
  std::error_code ec;
  const fs::file_status status = to_stdout ? fs::file_status() : fs::status(target, ec);
  if (fs::is_directory(status)) throw_output(path.string(), "is a folder, not a file");
  // Standard output and special files are written into, through a temporary file elsewhere:
  // replacing a device or a FIFO with a regular file would break whatever reads it.
  const bool write_into = to_stdout || (fs::exists(status) && !fs::is_regular_file(status));
  if (!write_into && target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw_output(path.string(), "cannot create folder: " + ec.message());
  }
  const fs::path temporary =
      write_into ? temporary_beside(fs::temp_directory_path() / (to_stdout ? fs::path("stdout") : target.filename())) : temporary_beside(target);
  const auto discard = [&] { fs::remove(temporary, ec); };
  try {
    write(temporary);
    if (!fs::is_regular_file(temporary, ec)) throw_output(path.string(), "cannot write the file");
    if (to_stdout) {
      copy_into(temporary, std::cout, "standard output");
    } else if (write_into) {
      std::ofstream out(target, std::ios::binary);
      copy_into(temporary, out, path.string());
    }
  } catch (...) {
    discard();
    throw;
  }
  if (write_into) {
    discard();
    return;
  }
  if (fs::exists(status)) fs::permissions(temporary, status.permissions(), ec);
  fs::rename(temporary, target, ec);
  if (ec) {
    const std::string reason = ec.message();
    discard();
    throw_output(path.string(), "cannot replace the file: " + reason);
  }
}

void write_text_file_atomic(const fs::path& path, const std::string& content) {
  write_file_atomic(path, [&](const fs::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw_output(path.string(), "cannot open for writing");
    out << content;
    out.flush();
    if (!out) throw_output(path.string(), "write failed");
  });
}

void write_json_file(const std::filesystem::path& path, const nlohmann::json& value) {
  write_text_file_atomic(path, value.dump(2) + "\n");
}

std::optional<std::int64_t> json_whole_number(const nlohmann::json& value, std::int64_t min, std::int64_t max) {
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (max >= 0 && v <= static_cast<std::uint64_t>(max) && static_cast<std::int64_t>(v) >= min) return static_cast<std::int64_t>(v);
    return std::nullopt;
  }
  if (value.is_number_integer()) {
    const auto v = value.get<std::int64_t>();
    if (v >= min && v <= max) return v;
  }
  return std::nullopt;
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

#include "opapack/core/paths.hpp"

#include <cstdlib>
#include <mutex>
#include <string>
#include <system_error>

namespace opapack {
namespace {

std::filesystem::path program_folder() {
  std::error_code error;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : self.parent_path();
}

std::mutex hint_mutex;
std::filesystem::path& share_hint() {
  static std::filesystem::path hint;
  return hint;
}

std::filesystem::path first_existing(const char* what) {
  const auto candidates = share_candidates(what);
  for (const auto& c : candidates) {
    std::error_code error;
    if (std::filesystem::is_directory(c, error)) return c;
  }
  return candidates.front();
}

}  // namespace

std::vector<std::filesystem::path> share_candidates(const char* what) {
  std::vector<std::filesystem::path> out;
  const std::string name(what);
  const char* variable = name == "models" ? "OPAPACK_MODELS" : "OPAPACK_DATA";
  if (const char* env = std::getenv(variable); env != nullptr && *env != '\0') out.emplace_back(env);
  {
    const std::lock_guard lock(hint_mutex);
    if (!share_hint().empty()) out.push_back(share_hint() / name);
  }
  if (const auto folder = program_folder(); !folder.empty()) {
    out.push_back((folder / ".." / "share" / "opapack" / name).lexically_normal());
    out.push_back(folder / "share" / "opapack" / name);
  }
  out.push_back(std::filesystem::path(OPAPACK_INSTALL_DATADIR) / "opapack" / name);
  return out;
}

void set_share_hint(const std::filesystem::path& share_opapack) {
  const std::lock_guard lock(hint_mutex);
  share_hint() = share_opapack;
}

std::filesystem::path data_dir() { return first_existing("data"); }
std::filesystem::path models_dir() { return first_existing("models"); }

}  // namespace opapack

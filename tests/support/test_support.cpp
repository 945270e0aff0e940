#include "test_support.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "opapack/catalog/shapes.hpp"

namespace opapack::test {

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("opapack_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void write_file(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << content;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

geometry::TriangleMesh box_mesh(const Eigen::Vector3d& size, const Eigen::Vector3d& origin) {
  return catalog::shapes::box(size.x(), size.y(), size.z(), origin);
}

catalog::CatalogObject box_object(const std::string& id, const Eigen::Vector3d& size, const properties::Properties& p,
                                  const std::string& subset) {
  catalog::CatalogObject o;
  o.id = id;
  o.name = id;
  o.category = "box";
  o.subset = subset;
  o.source = "test";
  o.properties = p;
  o.convex_parts.push_back(box_mesh(size));
  o.mesh = o.convex_parts.front();
  o.decomposition = catalog::Decomposition::kConstructed;
  catalog::finalize_object(o);
  return o;
}

CommandResult run_opapack(const std::string& args, const std::filesystem::path& home) {
  const auto out = home / "stdout.txt", err = home / "stderr.txt";
  const std::string command = "OPAPACK_HOME='" + home.string() + "' '" OPAPACK_BINARY "' " + args + " > '" + out.string() +
                              "' 2> '" + err.string() + "' < /dev/null";
  const int status = std::system(command.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

std::filesystem::path ycb_dir() {
  if (const char* env = std::getenv("OPAPACK_YCB_DIR"); env != nullptr && *env != '\0') {
    return std::filesystem::exists(std::filesystem::path(env) / "index.json") ? std::filesystem::path(env) : std::filesystem::path();
  }
  const std::filesystem::path dir = OPAPACK_YCB_DIR;
  return std::filesystem::exists(dir / "index.json") ? dir : std::filesystem::path();
}

}  // namespace opapack::test

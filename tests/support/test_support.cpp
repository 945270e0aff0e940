#include "test_support.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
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

properties::Properties with_flags(std::initializer_list<properties::Flag> flags, int density_level) {
  properties::Properties p;
  for (const properties::Flag f : flags) p.set(f, true);
  p.density_level = density_level;
  return p;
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

namespace {
// Binds a socket to a port of the OS's choice on 127.0.0.1; the port, or 0.
std::uint16_t bind_loopback(int fd) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof address;
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    return 0;
  }
  return ntohs(address.sin_port);
}
}  // namespace

std::uint16_t free_tcp_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return 0;
  const std::uint16_t port = bind_loopback(fd);
  close(fd);
  return port;
}

ListeningTcpPort::ListeningTcpPort() : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
  if (fd_ < 0) return;
  const std::uint16_t port = bind_loopback(fd_);
  if (port != 0 && listen(fd_, 1) == 0) port_ = port;
}

ListeningTcpPort::~ListeningTcpPort() {
  if (fd_ >= 0) close(fd_);
}

std::filesystem::path ycb_dir() {
  if (const char* env = std::getenv("OPAPACK_YCB_DIR"); env != nullptr && *env != '\0') {
    return std::filesystem::exists(std::filesystem::path(env) / "index.json") ? std::filesystem::path(env) : std::filesystem::path();
  }
  const std::filesystem::path dir = OPAPACK_YCB_DIR;
  return std::filesystem::exists(dir / "index.json") ? dir : std::filesystem::path();
}

}  // namespace opapack::test

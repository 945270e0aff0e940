#pragma once
// Shared helpers for opapack's tests: temporary folders, simple meshes, running the CLI.

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>

#include "opapack/catalog/object.hpp"

namespace opapack::test {

/// A fresh empty folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

void write_file(const std::filesystem::path& path, const std::string& content);
std::string read_file(const std::filesystem::path& path);

/// An axis-aligned box mesh [origin, origin + size], outward faces.
geometry::TriangleMesh box_mesh(const Eigen::Vector3d& size, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

/// Properties with `flags` set and the given density level (the default's), for test objects.
properties::Properties with_flags(std::initializer_list<properties::Flag> flags, int density_level = 2);

/// A finished catalog object made of boxes (each a convex part), for packing tests.
catalog::CatalogObject box_object(const std::string& id, const Eigen::Vector3d& size, const properties::Properties& p = {},
                                  const std::string& subset = "kitchen");

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};
/// Runs the opapack binary with `args` (shell-quoted by the caller), OPAPACK_HOME set to `home`.
CommandResult run_opapack(const std::string& args, const std::filesystem::path& home);

/// A TCP port on 127.0.0.1 that was free a moment ago (the OS picks it), for a test's server or
/// distributed job; tests that run at once get different ones.
std::uint16_t free_tcp_port();

/// A TCP port on 127.0.0.1 that this object listens on until it is destroyed: a port that
/// another program holds. port() is 0 when the OS gave none.
class ListeningTcpPort {
 public:
  ListeningTcpPort();
  ~ListeningTcpPort();
  ListeningTcpPort(const ListeningTcpPort&) = delete;
  ListeningTcpPort& operator=(const ListeningTcpPort&) = delete;
  std::uint16_t port() const { return port_; }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

/// The YCB folder, or empty when it is absent (tests then skip).
std::filesystem::path ycb_dir();

}  // namespace opapack::test

#pragma once
/// @file
/// The planning service over HTTP/1.1 (cpp-httplib): GET /v1/health, POST /v1/objects,
/// /v1/plan and /v1/pack, JSON in and out (docs/service.md). Bodies over the service's limit are
/// refused with 413 before they are read whole; every error reply is JSON.

#include <cstddef>
#include <memory>
#include <string>

#include "opapack/service/service.hpp"

namespace opapack::service {

struct HttpConfig {
  std::string host = "127.0.0.1";  ///< loopback by default: the service has no authentication
  int port = 8787;                 ///< 0: any free port (bind() tells which)
  std::size_t threads = 0;         ///< requests served at once; 0: one per core
  double io_timeout_s = 10;        ///< reading a request and writing a reply, seconds
};

class HttpServer {
 public:
  /// Serves `service`, which must outlive the server. @throws Error(kUsage) for a port outside
  /// 0..65535 or a non-positive timeout.
  HttpServer(PlanningService& service, HttpConfig config);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Binds the listening socket and returns its port.
  /// @throws Error(kUnavailable) naming host and port when it cannot bind.
  int bind();
  /// Serves on the bound socket until stop(); requests under way are finished first.
  void serve();
  /// Stops serve(); safe from any thread, and before serve() has started.
  void stop();
  /// Requests answered so far.
  std::size_t requests() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace opapack::service

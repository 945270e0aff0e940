#include "opapack/service/http_server.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include <fmt/format.h>
#define CPPHTTPLIB_OPENSSL_SUPPORT  // as Debian builds libcpp-httplib, so the classes match it
#include <httplib.h>

#include "opapack/core/error.hpp"

namespace opapack::service {

struct HttpServer::Impl {
  PlanningService& service;
  HttpConfig config;
  httplib::Server server;
  std::atomic<std::size_t> requests{0};
  std::atomic<bool> stop_requested{false};
  std::atomic<bool> serving{false};
  bool bound = false;

  Impl(PlanningService& s, HttpConfig c) : service(s), config(std::move(c)) {}

  void answer(const httplib::Request& request, httplib::Response& response) {
    const Reply reply = service.handle(request.method, request.path, request.body);
    response.status = reply.status;
    response.set_content(reply.body.dump(), "application/json");
    ++requests;
  }
};

HttpServer::HttpServer(PlanningService& service, HttpConfig config) : impl_(std::make_unique<Impl>(service, std::move(config))) {
  const auto& c = impl_->config;
  if (c.port < 0 || c.port > 65535) throw_usage(fmt::format("port {} must be in 0..65535", c.port));
  if (!(c.io_timeout_s > 0) || !std::isfinite(c.io_timeout_s)) throw_usage(fmt::format("I/O timeout {} s must be positive", c.io_timeout_s));
  const std::size_t threads = c.threads > 0 ? c.threads : std::max(1u, std::thread::hardware_concurrency());
  auto& server = impl_->server;
  server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server.set_payload_max_length(service.limits().max_body_bytes);
  // Replies go out at once: with Nagle's algorithm a reply written in two parts waits for the
  // client's delayed ACK, 40 ms on Linux (it held scripts/loadtest.sh to 65 requests/s).
  server.set_tcp_nodelay(true);
  // One request per connection: a worker waiting on an idle keep-alive connection would leave
  // the other clients queued behind it (with 8 clients on 2 threads, p99 78 ms instead of 20).
  server.set_keep_alive_max_count(1);
  const auto seconds = static_cast<time_t>(c.io_timeout_s);
  const auto microseconds = static_cast<time_t>((c.io_timeout_s - static_cast<double>(seconds)) * 1e6);
  server.set_read_timeout(seconds, microseconds);
  server.set_write_timeout(seconds, microseconds);
  Impl* impl = impl_.get();
  const auto route = [impl](const httplib::Request& request, httplib::Response& response) { impl->answer(request, response); };
  // Every path and verb goes to the service, which knows the endpoints and answers the rest.
  server.Get(".*", route);
  server.Post(".*", route);
  server.Put(".*", route);
  server.Delete(".*", route);
  server.Patch(".*", route);
  // What httplib refuses itself (a body over the limit, a malformed request line) gets a JSON
  // body too.
  server.set_error_handler([impl](const httplib::Request&, httplib::Response& response) {
    if (!response.body.empty()) return;
    const bool too_large = response.status == 413;
    const std::string kind = too_large ? "too_large" : response.status == 404 ? "not_found" : "bad_request";
    const std::string message = too_large ? fmt::format("the body exceeds the limit of {} bytes", impl->service.limits().max_body_bytes)
                                          : fmt::format("the request was refused with status {}", response.status);
    response.set_content(error_body(kind, "", message).dump(), "application/json");
    ++impl->requests;
  });
  server.set_exception_handler([impl](const httplib::Request&, httplib::Response& response, std::exception_ptr) {
    response.status = 500;
    response.set_content(error_body("internal", "", "the request failed inside the server").dump(), "application/json");
    ++impl->requests;
  });
}

HttpServer::~HttpServer() { stop(); }

int HttpServer::bind() {
  auto& c = impl_->config;
  const int port = c.port == 0 ? impl_->server.bind_to_any_port(c.host) : (impl_->server.bind_to_port(c.host, c.port) ? c.port : -1);
  if (port < 0) throw_unavailable(fmt::format("{}:{}", c.host, c.port), "cannot listen there (in use, or not an address of this machine)");
  impl_->bound = true;
  return port;
}

void HttpServer::serve() {
  if (!impl_->bound) throw_internal("HttpServer::serve before bind");
  impl_->serving = true;
  if (!impl_->stop_requested) impl_->server.listen_after_bind();
  impl_->serving = false;
}

void HttpServer::stop() {
  // httplib's stop() does nothing before its loop runs, so a stop that comes as serve() starts
  // waits for the loop (serve() itself returns at once when the stop came first).
  impl_->stop_requested = true;
  while (impl_->serving && !impl_->server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  impl_->server.stop();
}

std::size_t HttpServer::requests() const { return impl_->requests.load(); }

}  // namespace opapack::service

// opapack serve: the planning service over HTTP until SIGTERM or SIGINT (docs/service.md).
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include <unistd.h>

#include "commands.hpp"
#include "opapack/catalog/catalog.hpp"
#include "opapack/core/error.hpp"
#include "opapack/service/http_server.hpp"

namespace opapack::cli {
namespace {

int stop_pipe[2] = {-1, -1};  // the signal handler's way to the stopping thread

struct ServeOptions {
  service::HttpConfig http;
  service::ServiceConfig service;
};

int run_serve(const CommonOptions& common, ServeOptions options) {
  eval::RunConfig run;
  apply_common(common, run);
  options.service.cache_dir = run.cache_dir;
  if (options.service.models_dir.empty()) options.service.models_dir = run.models_dir;
  // SIGTERM and SIGINT write a byte to a pipe, and one thread reading it stops the server: the
  // handler may run on any thread (libraries start their own), and does nothing else.
  if (pipe(stop_pipe) != 0) throw_internal("serve: cannot create the stop pipe");
  struct sigaction action {};
  action.sa_handler = [](int) {
    const char byte = 1;
    (void)!write(stop_pipe[1], &byte, 1);
  };
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
  service::PlanningService planner(load_catalog(common), options.service);
  service::HttpServer server(planner, options.http);
  const int port = server.bind();
  const auto health = planner.health().body;
  std::string methods;
  for (const auto& m : health["methods"]) methods += (methods.empty() ? "" : ", ") + m.get<std::string>();
  std::printf("opapack serve: listening on http://%s:%d (%zu objects; methods %s)\n", options.http.host.c_str(), port,
              health["objects"].get<std::size_t>(), methods.c_str());
  std::fflush(stdout);
  std::thread stopper([&server] {
    char byte = 0;
    while (read(stop_pipe[0], &byte, 1) < 0 && errno == EINTR) {
    }
    server.stop();
  });
  server.serve();
  // serve() returns only after stop(): the stopper has read its byte and ended.
  stopper.join();
  std::printf("opapack serve: stopped after %zu requests\n", server.requests());
  return 0;
}

}  // namespace

Command add_serve_command(CLI::App& app, CommonOptions& common) {
  auto options = std::make_shared<ServeOptions>();
  auto& limits = options->service.limits;
  auto* serve = app.add_subcommand("serve", "Serve planning decisions over HTTP/JSON (docs/service.md) until SIGTERM or SIGINT");
  add_catalog_option(*serve, common);
  add_models_option(*serve, options->service.models_dir);
  serve->add_option("--host", options->http.host, "Address to listen on (no authentication: keep it on loopback or a trusted network)")
      ->capture_default_str();
  serve->add_option("--port", options->http.port, "TCP port (0: any free one, printed on start)")->check(CLI::Range(0, 65535))->capture_default_str();
  serve->add_option("--threads", options->http.threads, "Requests served at once (0: one per core)")->check(whole_number())->capture_default_str();
  serve->add_option("--time-limit", limits.time_limit_s, "Seconds a request may take before it is answered with 503")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return {serve, [&common, options] { return run_serve(common, *options); }};
}

}  // namespace opapack::cli

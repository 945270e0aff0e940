#pragma once
/// @file
/// The planning service's requests and replies, apart from any transport: one decision at a
/// time for objects a client names or registers, whole packs, and health. http_server.hpp serves
/// it over HTTP (`opapack serve`, docs/service.md). Every request and reply is JSON; a request
/// that cannot be served gets a 4xx reply whose `error` names the field, never an exception.
///
/// Thread safety: every member may be called from many threads at once. Registered objects and
/// the constant packing models built for each container are shared; each request takes its own
/// policy from a pool.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "opapack/catalog/catalog.hpp"

namespace opapack::service {

/// Bounds on what one request may ask for (docs/service.md lists them).
struct ServiceLimits {
  std::size_t max_body_bytes = 24u << 20;  ///< request body; a base64 mesh takes 4/3 of its bytes
  std::size_t max_mesh_bytes = 16u << 20;  ///< a registered mesh file, decoded
  std::size_t max_mesh_triangles = 200000;
  std::size_t max_registered_objects = 1000;  ///< over the server's life
  std::size_t max_buffer = 32;               ///< objects in a plan request's buffer
  std::size_t max_placed = 1000;             ///< objects already in the box
  std::size_t max_sequence_length = 1000;    ///< objects of one /v1/pack sequence
  int max_cells_per_side = 128;              ///< container grid (sizes / cell)
  std::size_t max_models = 16;               ///< packing models kept (one per container, cell and rules)
  /// Wall time a request may take, seconds. A request past it gets a 503 reply and its work is
  /// abandoned (it runs to its end on a detached thread; at most `max_overdue` at once).
  double time_limit_s = 30;
  std::size_t max_overdue = 4;
};

struct ServiceConfig {
  std::filesystem::path models_dir;  ///< the learned methods' models (<dir>/<method>/model.pt)
  std::filesystem::path cache_dir;   ///< orientation-map cache of model builds; empty: none
  ServiceLimits limits;
};

/// An HTTP-style reply: a status code and a JSON body.
struct Reply {
  int status = 200;
  nlohmann::json body;
};

class PlanningService {
 public:
  /// Serves the objects of `catalog` (and those registered later). Loads every learned method
  /// whose model is in `config.models_dir`; a missing model leaves that method out.
  /// @throws Error(kUsage) for limits out of range.
  PlanningService(catalog::Catalog catalog, ServiceConfig config);
  ~PlanningService();
  PlanningService(const PlanningService&) = delete;
  PlanningService& operator=(const PlanningService&) = delete;

  /// Routes `verb` ("GET", "POST") and `path` to the endpoint (404 unknown path, 405 wrong verb)
  /// and runs it under the time limit.
  Reply handle(const std::string& verb, const std::string& path, const std::string& body);

  /// GET /v1/health: {"status": "ok", "version", "commit", "methods": [...], "objects": n,
  /// "requests_overdue": requests past the time limit whose work is still running}.
  Reply health() const;
  /// POST /v1/objects, POST /v1/plan, POST /v1/pack, without the time limit: see docs/service.md.
  Reply register_object(const std::string& body);
  Reply plan(const std::string& body);
  Reply pack(const std::string& body);

  const ServiceLimits& limits() const;

  struct State;

 private:
  std::shared_ptr<State> state_;
};

/// The JSON body of an error reply: {"status": "error", "error": {"kind", "field", "message"}}.
/// `field` is the JSON path of the value at fault ("buffer[2]"), empty for the whole request.
nlohmann::json error_body(const std::string& kind, const std::string& field, const std::string& message);

}  // namespace opapack::service

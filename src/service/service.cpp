#include "opapack/service/service.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "opapack/catalog/object.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/text.hpp"
#include "opapack/core/version.hpp"
#include "opapack/eval/evaluation.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/packing/model.hpp"
#include "opapack/packing/policy.hpp"
#include "opapack/packing/rules.hpp"
#include "opapack/packing/scene.hpp"
#include "opapack/properties/properties_io.hpp"
#include "request_fields.hpp"

namespace opapack::service {
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

// The catalog as of one registration, with the models built for it: registering an object
// makes a new generation, and requests under way keep the one they started with.
struct Generation {
  std::shared_ptr<const catalog::Catalog> catalog;
  std::mutex mutex;
  std::map<std::string, std::shared_future<std::shared_ptr<const packing::PackingModel>>> models;
};

std::string model_key(const packing::ContainerConfig& c, const packing::PackingRules& rules) {
  return fmt::format("{:.9g} {:.9g} {:.9g} {:.9g} {}", c.width_m, c.length_m, c.height_m, c.cell_m, packing::rules_json(rules).dump());
}

// Policies keep scratch between calls, so each request leases one of its own; leases return
// them for the next request with the same settings.
class PolicyPool {
 public:
  class Lease {
   public:
    Lease(PolicyPool& pool, std::string key, std::unique_ptr<packing::Policy> policy)
        : pool_(pool), key_(std::move(key)), policy_(std::move(policy)) {}
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease() { pool_.give_back(key_, std::move(policy_)); }
    packing::Policy& operator*() const { return *policy_; }
    packing::Policy* operator->() const { return policy_.get(); }

   private:
    PolicyPool& pool_;
    std::string key_;
    std::unique_ptr<packing::Policy> policy_;
  };

  Lease lease(const std::string& method, const eval::RunConfig& run) {
    const std::string key = key_of(method, run);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      auto& idle = idle_[key];
      if (!idle.empty()) {
        auto policy = std::move(idle.back());
        idle.pop_back();
        return Lease(*this, key, std::move(policy));
      }
    }
    return Lease(*this, key, eval::make_run_policy(method, run));
  }
  /// Keeps a policy made for (method, run) for the next lease with those settings.
  void keep(const std::string& method, const eval::RunConfig& run, std::unique_ptr<packing::Policy> policy) {
    give_back(key_of(method, run), std::move(policy));
  }

 private:
  static std::string key_of(const std::string& method, const eval::RunConfig& run) {
    return fmt::format("{}|{}|{:.9g}|{}|{}|{:.9g}|{}", method, run.safety, run.metrics.close_distance_m, run.safety_options.lookahead_depth,
                       run.safety_options.lookahead_width, run.safety_options.margin_m, packing::rules_json(run.rules).dump());
  }
  void give_back(const std::string& key, std::unique_ptr<packing::Policy> policy) {
    const std::lock_guard<std::mutex> lock(mutex_);
    idle_[key].push_back(std::move(policy));
  }
  std::mutex mutex_;
  std::map<std::string, std::vector<std::unique_ptr<packing::Policy>>> idle_;
};

Reply error_reply(int status, const std::string& kind, const std::string& field, const std::string& message) {
  return {status, error_body(kind, field, message)};
}

}  // namespace

struct PlanningService::State {
  ServiceConfig config;
  std::vector<std::string> methods;  ///< loaded and servable
  mutable std::mutex latest_mutex;
  std::shared_ptr<Generation> latest;  ///< the generation new requests take
  std::size_t registered = 0;
  std::mutex registration_mutex;  ///< one registration at a time: each makes the next generation
  PolicyPool policies;
  std::atomic<std::size_t> overdue{0};

  std::shared_ptr<Generation> current() const {
    const std::lock_guard<std::mutex> lock(latest_mutex);
    return latest;
  }

  // The model for a container and rules over every object of the generation, built once; other
  // requests for it wait for the first one's build.
  std::shared_ptr<const packing::PackingModel> model(Generation& g, const packing::ContainerConfig& container, const packing::PackingRules& rules) {
    const std::string key = model_key(container, rules);
    std::unique_lock<std::mutex> lock(g.mutex);
    if (const auto found = g.models.find(key); found != g.models.end()) {
      const auto future = found->second;
      lock.unlock();
      return future.get();
    }
    if (g.models.size() >= config.limits.max_models) g.models.clear();  // requests under way keep theirs
    std::promise<std::shared_ptr<const packing::PackingModel>> promise;
    const auto future = promise.get_future().share();
    g.models.emplace(key, future);
    lock.unlock();
    try {
      promise.set_value(std::make_shared<const packing::PackingModel>(*g.catalog, container, std::vector<std::size_t>{}, 1, config.cache_dir, rules));
    } catch (...) {
      promise.set_exception(std::current_exception());
    }
    return future.get();
  }

  eval::RunConfig run_config(const packing::ContainerConfig& container) const {
    eval::RunConfig run;
    run.container = container;
    run.models_dir = config.models_dir;
    run.cache_dir = config.cache_dir;
    return run;
  }

  std::string method_field(const json& j) const {
    const std::string method = string_field(required(j, "method"), "method");
    if (std::find(methods.begin(), methods.end(), method) != methods.end()) return method;
    std::string known;
    for (const auto& m : methods) known += (known.empty() ? "" : ", ") + m;
    throw RequestError(400, "unknown_method", "method", "unknown method '" + method + "' (this server has: " + known + ")");
  }

  packing::ContainerConfig container_field(const json& j, const std::vector<double>& default_cm) const {
    const auto found = j.find("container_cm");
    const std::vector<double> cm = found == j.end() ? default_cm : numbers_field(*found, "container_cm", 3);
    packing::ContainerConfig c;
    c.width_m = cm[0] / 100, c.length_m = cm[1] / 100, c.height_m = cm[2] / 100;
    if (j.contains("cell_cm")) {
      const double cell_cm = number_field(j["cell_cm"], "cell_cm");
      if (!(cell_cm > 0)) throw_field("cell_cm", fmt::format("field 'cell_cm' value {} is not positive", cell_cm));
      c.cell_m = cell_cm / 100;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(cm[i] > 0)) throw_field(fmt::format("container_cm[{}]", i), fmt::format("field 'container_cm[{}]' value {} is not positive", i, cm[i]));
    }
    try {
      c.validate();
    } catch (const Error& e) {
      throw_field("container_cm", e.what());
    }
    const int side = config.limits.max_cells_per_side;
    if (c.nx() > side || c.ny() > side) {
      throw RequestError(413, "too_large", "cell_cm", fmt::format("the container grid of {} x {} cells exceeds the limit of {} x {}", c.nx(), c.ny(), side, side));
    }
    return c;
  }

  // The run options both plan and pack take: safety, its search, d_close and rules.
  void run_options(const json& j, eval::RunConfig& run) const {
    if (j.contains("safety")) {
      run.safety = string_field(j["safety"], "safety");
      if (run.safety != "none" && run.safety != "hard") throw_field("safety", "field 'safety' value '" + run.safety + "' is not none or hard");
    }
    if (j.contains("close_cm")) {
      const double close_cm = number_field(j["close_cm"], "close_cm");
      if (!(close_cm > 0) || close_cm > 10) throw_field("close_cm", fmt::format("field 'close_cm' value {} is not in (0, 10]", close_cm));
      run.metrics.close_distance_m = close_cm / 100;
    }
    if (j.contains("lookahead_depth")) run.safety_options.lookahead_depth = static_cast<int>(integer_field(j["lookahead_depth"], "lookahead_depth", 1, 4));
    if (j.contains("lookahead_width")) run.safety_options.lookahead_width = static_cast<int>(integer_field(j["lookahead_width"], "lookahead_width", 1, 16));
    if (j.contains("rules")) {
      try {
        run.rules = packing::parse_rules(j["rules"], "request");
      } catch (const Error& e) {
        throw_field("rules", e.what());
      }
    }
  }

  std::size_t object_index(const catalog::Catalog& catalog, const json& value, const std::string& field) const {
    const std::string id = string_field(value, field);
    const catalog::CatalogObject* object = catalog.find(id);
    if (object == nullptr) throw RequestError(400, "unknown_object", field, "unknown object id '" + id + "' (register it with POST /v1/objects)");
    return static_cast<std::size_t>(object - catalog.objects().data());
  }

  Reply plan(const std::string& body) {
    const json j = parse_object(body);
    check_known_fields(j, {"container_cm", "cell_cm", "method", "buffer", "placed", "heightmap_m", "safety", "rules", "close_cm", "lookahead_depth",
                           "lookahead_width"});
    required(j, "container_cm");
    const auto container = container_field(j, {});
    const std::string method = method_field(j);
    eval::RunConfig run = run_config(container);
    run_options(j, run);
    if (j.contains("placed") && j.contains("heightmap_m")) throw_field("heightmap_m", "give 'placed' or 'heightmap_m', not both");
    const auto& limits = config.limits;
    const json& buffer_json = array_field(required(j, "buffer"), "buffer", limits.max_buffer);
    if (buffer_json.empty()) throw_field("buffer", "field 'buffer' is empty: there is nothing to place");
    const auto generation = current();
    const catalog::Catalog& catalog = *generation->catalog;
    std::vector<std::size_t> buffer;
    for (std::size_t i = 0; i < buffer_json.size(); ++i) buffer.push_back(object_index(catalog, buffer_json[i], fmt::format("buffer[{}]", i)));
    std::vector<packing::PosedObject> placed;
    if (j.contains("placed")) {
      const json& list = array_field(j["placed"], "placed", limits.max_placed);
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = fmt::format("placed[{}]", i);
        if (!list[i].is_object()) throw_field(where, "field '" + where + "' is not an object");
        check_known_fields(list[i], {"id", "translation_m", "quaternion_wxyz"}, where);
        packing::PosedObject p{object_index(catalog, required(list[i], "id", where), where + ".id"), pose_field(list[i], where)};
        // An object far outside the box would only make a huge grid: the box and a metre round it.
        const Eigen::Vector3d t = p.pose.translation();
        if (t.x() < -1 || t.y() < -1 || t.z() < -1 || t.x() > container.width_m + 1 || t.y() > container.length_m + 1 || t.z() > container.height_m + 1) {
          throw_field(where + ".translation_m", "field '" + where + ".translation_m' is more than 1 m outside the container");
        }
        placed.push_back(p);
      }
    }
    const auto model = this->model(*generation, container, run.rules);
    packing::PackingState state = packing::state_from_scene(*model, placed, buffer);
    if (j.contains("heightmap_m")) state.set_heightmap(heightmap_field(j["heightmap_m"], container));
    auto policy = policies.lease(method, run);
    const auto start = Clock::now();
    std::vector<packing::ScoredChoice> choices;
    policy->reset(*model, state);
    policy->rank(*model, state, 1, packing::admit_all(), choices);
    const double decision_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (choices.empty()) return {200, {{"status", "no_placement"}, {"decision_ms", decision_ms}}};
    const auto& choice = choices.front();
    const auto& p = choice.placement;
    const auto& orientation = model->object(p.object).orientations[static_cast<std::size_t>(p.orientation)];
    json out = {{"status", "ok"}, {"object", catalog.objects()[p.object].id}, {"buffer_index", choice.buffer_slot}};
    out.update(packing::pose_json(packing::placement_pose(*model, p)));
    out["stable_pose"] = orientation.pose;
    out["yaw_deg"] = orientation.yaw * 45;
    out["placement"] = {{"orientation", p.orientation}, {"cell", {p.x, p.y}}, {"z_m", static_cast<double>(p.z_m)}};
    out["score"] = choice.score;
    out["decision_ms"] = decision_ms;
    return {200, out};
  }

  static std::vector<float> heightmap_field(const json& value, const packing::ContainerConfig& c) {
    const std::string field = "heightmap_m";
    if (!value.is_array() || value.size() != static_cast<std::size_t>(c.nx())) {
      throw_field(field, fmt::format("field 'heightmap_m' is not a list of {} rows (one per cell along x) of {} heights", c.nx(), c.ny()));
    }
    std::vector<float> hc;
    hc.reserve(c.cells());
    for (int x = 0; x < c.nx(); ++x) {
      const json& row = value[static_cast<std::size_t>(x)];
      if (!row.is_array() || row.size() != static_cast<std::size_t>(c.ny())) throw_field(fmt::format("heightmap_m[{}]", x), fmt::format("field 'heightmap_m[{}]' is not a list of {} heights", x, c.ny()));
      for (int y = 0; y < c.ny(); ++y) {
        const std::string cell = fmt::format("heightmap_m[{}][{}]", x, y);
        const double h = number_field(row[static_cast<std::size_t>(y)], cell);
        if (h < 0 || h > c.height_m) throw_field(cell, fmt::format("field '{}' value {} m is outside 0..{} m (the container's height)", cell, h, c.height_m));
        hc.push_back(static_cast<float>(h));
      }
    }
    return hc;
  }

  Reply pack(const std::string& body) {
    const json j = parse_object(body);
    check_known_fields(j, {"method", "subset", "seed", "sequence_length", "buffer_size", "container_cm", "cell_cm", "physics", "safety", "rules",
                           "close_cm", "lookahead_depth", "lookahead_width", "boxes"});
    const std::string method = method_field(j);
    eval::RunConfig run = run_config(container_field(j, {32, 32, 30}));
    run_options(j, run);
    const auto generation = current();
    const catalog::Catalog& catalog = *generation->catalog;
    if (j.contains("subset")) {
      run.subset = string_field(j["subset"], "subset");
      const auto counts = catalog.subset_counts();
      if (run.subset != "all" && counts.find(run.subset) == counts.end()) {
        std::string known = "all";
        for (const auto& [name, count] : counts) known += ", " + name;
        throw_field("subset", "unknown subset '" + run.subset + "' (known: " + known + ")");
      }
    }
    if (j.contains("seed")) run.seed = static_cast<std::uint64_t>(integer_field(j["seed"], "seed", 0, std::numeric_limits<long long>::max()));
    if (j.contains("sequence_length")) {
      run.sequence_length = static_cast<std::size_t>(integer_field(j["sequence_length"], "sequence_length", 1, static_cast<long long>(config.limits.max_sequence_length)));
    }
    if (j.contains("buffer_size")) run.episode.buffer_size = static_cast<std::size_t>(integer_field(j["buffer_size"], "buffer_size", 1, 100));
    if (j.contains("physics")) {
      run.physics = string_field(j["physics"], "physics");
      if (run.physics != "none" && run.physics != "bullet") throw_field("physics", "field 'physics' value '" + run.physics + "' is not none or bullet");
    }
    if (j.contains("boxes")) {
      if (j["boxes"] == "auto") {
        run.boxes_auto = true;
      } else {
        run.max_boxes = static_cast<std::size_t>(integer_field(j["boxes"], "boxes", 1, 100));
      }
    }
    json out = eval::pack_json(catalog, eval::run_pack(catalog, run, method));
    out["status"] = "ok";
    return {200, out};
  }

  Reply register_object(const std::string& body) {
    const json j = parse_object(body);
    if (j.contains("catalog_id")) {
      check_known_fields(j, {"catalog_id"});
      const auto generation = current();
      const std::size_t index = object_index(*generation->catalog, j["catalog_id"], "catalog_id");
      return {200, {{"status", "ok"}, {"id", generation->catalog->objects()[index].id}, {"registered", false}}};
    }
    check_known_fields(j, {"id", "name", "category", "mesh", "properties", "mass_kg"});
    const auto& limits = config.limits;
    catalog::CatalogObject object;
    object.name = string_field(required(j, "name"), "name");
    object.category = j.contains("category") ? string_field(j["category"], "category") : "registered";
    object.subset = "registered";
    const json& mesh = required(j, "mesh");
    if (!mesh.is_object()) throw_field("mesh", "field 'mesh' is not an object");
    check_known_fields(mesh, {"format", "base64", "scale"}, "mesh");
    const std::string format = string_field(required(mesh, "format", "mesh"), "mesh.format");
    const std::string& text = string_field(required(mesh, "base64", "mesh"), "mesh.base64");
    if (text.size() / 4 * 3 > limits.max_mesh_bytes) {
      throw RequestError(413, "too_large", "mesh.base64", fmt::format("the mesh exceeds the limit of {} bytes", limits.max_mesh_bytes));
    }
    const auto bytes = base64_decode(text);
    if (!bytes) throw_field("mesh.base64", "field 'mesh.base64' is not base64 text");
    try {
      object.mesh = geometry::load_mesh_from_memory(*bytes, format, "mesh");
    } catch (const Error& e) {
      throw_field("mesh", e.what());
    }
    if (object.mesh.faces.size() > limits.max_mesh_triangles) {
      throw RequestError(413, "too_large", "mesh", fmt::format("the mesh has {} triangles, more than the limit of {}", object.mesh.faces.size(), limits.max_mesh_triangles));
    }
    if (mesh.contains("scale")) {
      const double scale = number_field(mesh["scale"], "mesh.scale");
      if (!(scale > 0)) throw_field("mesh.scale", fmt::format("field 'mesh.scale' value {} is not positive", scale));
      for (auto& v : object.mesh.vertices) v *= scale;
    }
    try {
      object.properties = properties::from_json(required(j, "properties"), "request", "properties");
    } catch (const Error& e) {
      throw_field("properties", e.what());
    }
    if (j.contains("mass_kg")) {
      const double mass = number_field(j["mass_kg"], "mass_kg");
      if (!(mass > 0)) throw_field("mass_kg", fmt::format("field 'mass_kg' value {} is not positive", mass));
      object.measured_mass_kg = mass;
    }
    const std::lock_guard<std::mutex> lock(registration_mutex);
    if (registered >= limits.max_registered_objects) {
      throw RequestError(413, "too_large", "", fmt::format("this server has registered {} objects, its limit", registered));
    }
    const auto generation = current();
    if (j.contains("id")) {
      object.id = string_field(j["id"], "id");
      try {
        catalog::check_object_id(object.id, "request");
      } catch (const Error& e) {
        throw_field("id", e.what());
      }
      if (generation->catalog->find(object.id) != nullptr) throw RequestError(409, "id_taken", "id", "object id '" + object.id + "' is already in use");
    } else {
      for (std::size_t n = registered + 1; object.id.empty() || generation->catalog->find(object.id) != nullptr; ++n) object.id = fmt::format("registered-{}", n);
    }
    object.source = "request:" + object.id;
    try {
      catalog::finalize_object(object);
    } catch (const Error& e) {
      throw_field("mesh", e.what());
    }
    json out = {{"status", "ok"}, {"id", object.id}, {"registered", true}, {"parts", object.convex_parts.size()},
                {"weight_kg", object.measured_mass_kg.value_or(object.weight_kg)}, {"warnings", object.warnings}};
    auto next = std::make_shared<Generation>();
    auto catalog = std::make_shared<catalog::Catalog>(*generation->catalog);
    try {
      catalog->add(std::move(object));
    } catch (const Error& e) {
      throw RequestError(409, "id_taken", "id", e.what());
    }
    next->catalog = std::move(catalog);
    {
      const std::lock_guard<std::mutex> swap(latest_mutex);
      latest = std::move(next);
    }
    ++registered;
    return {200, out};
  }
};

namespace {

// Runs an endpoint and turns every failure into a reply: the request's own errors name their
// field; errors from the modules (a mesh that does not decompose, a rules clash) are the
// request's too; anything else is the server's.
Reply guarded(const std::function<Reply()>& endpoint) {
  try {
    return endpoint();
  } catch (const RequestError& e) {
    return error_reply(e.status, e.kind, e.field, e.what());
  } catch (const Error& e) {
    switch (e.kind()) {
      case ErrorKind::kUsage:
      case ErrorKind::kInput: return error_reply(400, "invalid_request", "", e.what());
      case ErrorKind::kUnavailable: return error_reply(503, "unavailable", "", e.what());
      default: return error_reply(500, "internal", "", e.what());
    }
  } catch (const std::bad_alloc&) {
    return error_reply(503, "unavailable", "", "out of memory");
  } catch (const std::exception& e) {
    return error_reply(500, "internal", "", e.what());
  }
}

}  // namespace

json error_body(const std::string& kind, const std::string& field, const std::string& message) {
  return {{"status", "error"}, {"error", {{"kind", kind}, {"field", field}, {"message", message}}}};
}

PlanningService::PlanningService(catalog::Catalog catalog, ServiceConfig config) : state_(std::make_shared<State>()) {
  const auto& l = config.limits;
  if (!(l.time_limit_s > 0) || !std::isfinite(l.time_limit_s)) throw_usage(fmt::format("request time limit {} s must be positive", l.time_limit_s));
  if (l.max_cells_per_side < 1 || l.max_cells_per_side > 1024) {
    throw_usage(fmt::format("container grid limit {} cells must be in 1..1024", l.max_cells_per_side));
  }
  if (l.max_models == 0) throw_usage("model cache size 0 must be at least 1");
  state_->config = std::move(config);
  auto generation = std::make_shared<Generation>();
  generation->catalog = std::make_shared<const catalog::Catalog>(std::move(catalog));
  state_->latest = std::move(generation);
  const eval::RunConfig run = state_->run_config({});
  for (const auto& method : eval::available_methods()) {
    try {
      // Made once to see whether its model is there, and kept for the first request.
      state_->policies.keep(method, run, eval::make_run_policy(method, run));
      state_->methods.push_back(method);
    } catch (const Error&) {
      // Its model is not there: the method is left out of this server's list.
    }
  }
}

PlanningService::~PlanningService() = default;

const ServiceLimits& PlanningService::limits() const { return state_->config.limits; }

Reply PlanningService::health() const {
  const auto generation = state_->current();
  return {200,
          {{"status", "ok"},
           {"version", version()},
           {"commit", git_commit()},
           {"methods", state_->methods},
           {"objects", generation->catalog->size()},
           {"requests_overdue", state_->overdue.load()}}};
}

Reply PlanningService::register_object(const std::string& body) {
  return guarded([&] { return state_->register_object(body); });
}
Reply PlanningService::plan(const std::string& body) {
  return guarded([&] { return state_->plan(body); });
}
Reply PlanningService::pack(const std::string& body) {
  return guarded([&] { return state_->pack(body); });
}

Reply PlanningService::handle(const std::string& verb, const std::string& path, const std::string& body) {
  using Endpoint = Reply (State::*)(const std::string&);
  static const std::map<std::string, Endpoint> kPost = {
      {"/v1/objects", &State::register_object}, {"/v1/plan", &State::plan}, {"/v1/pack", &State::pack}};
  if (path == "/v1/health") {
    if (verb != "GET") return error_reply(405, "method_not_allowed", "", "/v1/health takes GET, not " + verb);
    return health();
  }
  const auto endpoint = kPost.find(path);
  if (endpoint == kPost.end()) return error_reply(404, "not_found", "", "no endpoint '" + path + "' (known: /v1/health, /v1/objects, /v1/plan, /v1/pack)");
  if (verb != "POST") return error_reply(405, "method_not_allowed", "", path + " takes POST, not " + verb);
  const auto& limits = state_->config.limits;
  if (body.size() > limits.max_body_bytes) {
    return error_reply(413, "too_large", "", fmt::format("the body of {} bytes exceeds the limit of {}", body.size(), limits.max_body_bytes));
  }
  if (state_->overdue.load() >= limits.max_overdue) {
    return error_reply(503, "busy", "", fmt::format("{} requests past the time limit are still running; try again later", state_->overdue.load()));
  }
  // The work runs on a thread of its own, so that a request past the limit can be answered.
  // Its state is shared: abandoned work finishes safely after the reply, and whichever of the
  // two ends last (the work, or the wait for it) counts it out of the overdue ones.
  auto task = std::make_shared<std::packaged_task<Reply()>>([state = state_, fn = endpoint->second, body] {
    return guarded([&] { return ((*state).*fn)(body); });
  });
  auto finished_or_abandoned = std::make_shared<std::atomic<bool>>(false);
  auto result = task->get_future();
  std::thread worker([task, finished_or_abandoned, state = state_] {
    (*task)();
    if (finished_or_abandoned->exchange(true)) --state->overdue;
  });
  if (result.wait_for(std::chrono::duration<double>(limits.time_limit_s)) != std::future_status::ready) {
    ++state_->overdue;
    if (!finished_or_abandoned->exchange(true)) {
      worker.detach();
      return error_reply(503, "timeout", "", fmt::format("the request took longer than the limit of {} s", limits.time_limit_s));
    }
    --state_->overdue;  // it finished just now
  }
  worker.join();
  return result.get();
}

}  // namespace opapack::service

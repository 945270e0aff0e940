// The planning service: decisions agree with whole packs, malformed requests get 4xx JSON errors
// naming the field, registered meshes are planned with, the time limit holds, and HTTP works.
#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "opapack/catalog/catalog.hpp"
#include "opapack/core/text.hpp"
#include "opapack/eval/evaluation.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/packing/model.hpp"
#include "opapack/packing/state.hpp"
#include "opapack/service/http_server.hpp"
#include "opapack/service/service.hpp"
#include "test_support.hpp"
// Last: <resolv.h>, which httplib includes, defines _res, a name Eigen's headers use.
#define CPPHTTPLIB_OPENSSL_SUPPORT
#include <httplib.h>

namespace opapack::service {
namespace {
using nlohmann::json;

const std::filesystem::path kModels = std::filesystem::path(OPAPACK_SOURCE_DIR) / "models";

const catalog::Catalog& builtin() {
  static const catalog::Catalog catalog = catalog::builtin_catalog();
  return catalog;
}

// The time limit is tested on its own: under the sanitizers, building a model of the whole
// built-in catalog takes longer than the default limit.
ServiceConfig untimed() {
  ServiceConfig config;
  config.limits.time_limit_s = 3600;
  return config;
}

ServiceConfig config_with_models() {
  ServiceConfig config = untimed();
  config.models_dir = kModels;
  return config;
}

// One service for the tests that do not need their own: its models are built once.
PlanningService& shared_service() {
  static PlanningService service(builtin(), config_with_models());
  return service;
}

Reply post(PlanningService& service, const std::string& path, const json& body) { return service.handle("POST", path, body.dump()); }

bool has_method(PlanningService& service, const std::string& method) {
  const auto methods = service.health().body["methods"];
  return std::find(methods.begin(), methods.end(), method) != methods.end();
}

// The pack of one sequence, and the plan request for its step `k`: the first k placements in the
// box at the poses the pack wrote, the buffer as the pack held it then.
struct PackStep {
  json request;
  json expected;  ///< the pack's placement k
};

PackStep pack_step(const std::string& method, std::size_t k) {
  eval::RunConfig run;
  run.subset = "kitchen";
  run.sequence_length = 16;
  run.seed = 5;
  run.models_dir = kModels;
  const json packed = eval::pack_json(builtin(), eval::run_pack(builtin(), run, method));
  const auto& placements = packed["placements"];
  EXPECT_GT(placements.size(), k);
  std::vector<std::string> sequence = packed["sequence"];
  std::vector<std::string> buffer(sequence.begin(), sequence.begin() + 10);
  std::size_t next = 10;
  json placed = json::array();
  for (std::size_t i = 0; i < k; ++i) {
    const std::string id = placements[i]["object"];
    buffer.erase(std::find(buffer.begin(), buffer.end(), id));
    if (next < sequence.size()) buffer.push_back(sequence[next++]);
    placed.push_back({{"id", id}, {"translation_m", placements[i]["pose"]["translation_m"]}, {"quaternion_wxyz", placements[i]["pose"]["quaternion_wxyz"]}});
  }
  return {{{"container_cm", {32, 32, 30}}, {"method", method}, {"buffer", buffer}, {"placed", placed}}, placements[k]};
}

void expect_same_placement(const json& reply, const json& expected) {
  ASSERT_EQ(reply["status"], "ok") << reply.dump();
  EXPECT_EQ(reply["object"], expected["object"]);
  EXPECT_EQ(reply["placement"]["orientation"], expected["orientation"]);
  EXPECT_EQ(reply["placement"]["cell"], expected["cell"]);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(reply["translation_m"][i].get<double>(), expected["pose"]["translation_m"][i].get<double>(), 1e-9);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(reply["quaternion_wxyz"][i].get<double>(), expected["pose"]["quaternion_wxyz"][i].get<double>(), 1e-9);
}

TEST(Service, HealthNamesVersionAndLoadedMethods) {
  const Reply reply = shared_service().handle("GET", "/v1/health", "");
  EXPECT_EQ(reply.status, 200);
  EXPECT_EQ(reply.body["status"], "ok");
  EXPECT_FALSE(reply.body["version"].get<std::string>().empty());
  EXPECT_TRUE(has_method(shared_service(), "hm"));
  EXPECT_TRUE(has_method(shared_service(), "opa"));  // the shipped model loads
  EXPECT_EQ(reply.body["objects"], builtin().size());
}

TEST(Service, AMethodWhoseModelIsMissingIsLeftOut) {
  test::TempDir empty;
  ServiceConfig config = untimed();
  config.models_dir = empty.path();
  PlanningService service(builtin(), config);
  EXPECT_TRUE(has_method(service, "dbl"));
  EXPECT_FALSE(has_method(service, "opa"));
  const Reply reply = post(service, "/v1/plan", {{"container_cm", {32, 32, 30}}, {"method", "opa"}, {"buffer", {"soup_can_01"}}});
  EXPECT_EQ(reply.status, 400);
  EXPECT_EQ(reply.body["error"]["kind"], "unknown_method");
  EXPECT_EQ(reply.body["error"]["field"], "method");
}

TEST(Service, ADecisionIsThePacksNextPlacementForHeuristicAndLearnedMethods) {
  for (const std::string method : {"hm", "dbl", "opa"}) {
    for (const std::size_t k : {0u, 4u, 9u}) {
      SCOPED_TRACE(method + " after " + std::to_string(k) + " placements");
      const PackStep step = pack_step(method, k);
      const Reply reply = post(shared_service(), "/v1/plan", step.request);
      EXPECT_EQ(reply.status, 200);
      expect_same_placement(reply.body, step.expected);
    }
  }
}

TEST(Service, TheSameRequestGetsTheSameDecision) {
  const PackStep step = pack_step("opa", 6);
  json first = post(shared_service(), "/v1/plan", step.request).body;
  json second = post(shared_service(), "/v1/plan", step.request).body;
  first.erase("decision_ms");
  second.erase("decision_ms");
  EXPECT_EQ(first, second);
}

TEST(Service, AHeightmapStandsInForThePlacedObjects) {
  // hm plans on the heightmap alone, so the pack's heightmap gives the pack's choice.
  const PackStep step = pack_step("hm", 5);
  eval::RunConfig run;
  run.subset = "kitchen";
  run.sequence_length = 16;
  run.seed = 5;
  const auto full = eval::run_pack(builtin(), run, "hm");
  packing::PackingState after_five(*full.model, {}, 0);
  for (std::size_t i = 0; i < 5; ++i) after_five.apply(*full.model, full.episode.final_state.placed()[i].placement);
  const auto& hc = after_five.heightmap();
  const int nx = full.model->config().nx(), ny = full.model->config().ny();
  json rows = json::array();
  for (int x = 0; x < nx; ++x) {
    json row = json::array();
    for (int y = 0; y < ny; ++y) row.push_back(static_cast<double>(hc[static_cast<std::size_t>(x * ny + y)]));
    rows.push_back(row);
  }
  json request = step.request;
  request.erase("placed");
  request["heightmap_m"] = rows;
  const Reply reply = post(shared_service(), "/v1/plan", request);
  EXPECT_EQ(reply.status, 200) << reply.body.dump();
  EXPECT_EQ(reply.body["object"], step.expected["object"]);
  EXPECT_EQ(reply.body["placement"]["cell"], step.expected["cell"]);
}

TEST(Service, AFullBoxHasNoPlacement) {
  json rows = json::array();
  for (int x = 0; x < 32; ++x) rows.push_back(std::vector<double>(32, 0.30));
  const Reply reply = post(shared_service(), "/v1/plan", {{"container_cm", {32, 32, 30}}, {"method", "hm"}, {"buffer", {"soup_can_01"}}, {"heightmap_m", rows}});
  EXPECT_EQ(reply.status, 200);
  EXPECT_EQ(reply.body["status"], "no_placement");
}

TEST(Service, PackGivesThePackCommandsResult) {
  const json request = {{"method", "minz"}, {"subset", "kitchen"}, {"seed", 9}, {"sequence_length", 12}};
  const Reply reply = post(shared_service(), "/v1/pack", request);
  ASSERT_EQ(reply.status, 200) << reply.body.dump();
  eval::RunConfig run;
  run.subset = "kitchen";
  run.seed = 9;
  run.sequence_length = 12;
  const json expected = eval::pack_json(builtin(), eval::run_pack(builtin(), run, "minz"));
  EXPECT_EQ(reply.body["placements"], expected["placements"]);
  EXPECT_EQ(reply.body["sequence"], expected["sequence"]);
  EXPECT_EQ(reply.body["metrics"]["compactness"], expected["metrics"]["compactness"]);
}

// What 20-odd kinds of malformed request get: a 4xx status and an error naming the field.
TEST(Service, MalformedRequestsGetFourHundredsNamingTheField) {
  const json plan = {{"container_cm", {32, 32, 30}}, {"method", "hm"}, {"buffer", {"soup_can_01"}}};
  const auto with = [&](const std::string& key, const json& value) {
    json j = plan;
    j[key] = value;
    return j.dump();
  };
  const auto without = [&](const std::string& key) {
    json j = plan;
    j.erase(key);
    return j.dump();
  };
  const json placed_ok = {{"id", "soup_can_01"}, {"translation_m", {0.05, 0.05, 0}}, {"quaternion_wxyz", {1, 0, 0, 0}}};
  json placed_no_rotation = placed_ok;
  placed_no_rotation.erase("quaternion_wxyz");
  json placed_zero_rotation = placed_ok;
  placed_zero_rotation["quaternion_wxyz"] = {0, 0, 0, 0};
  json placed_far = placed_ok;
  placed_far["translation_m"] = {50, 0, 0};
  const std::string cube = base64_encode(geometry::to_obj_text(test::box_mesh({0.05, 0.05, 0.05})).data(),
                                         geometry::to_obj_text(test::box_mesh({0.05, 0.05, 0.05})).size());
  const json properties = {{"soft", false}, {"sharp", false}, {"fragile", false}, {"density_level", 2}, {"medicine", false},
                           {"edible", false}, {"household_chemical", false}, {"ignition", false}, {"flammable", false}};
  const auto object = [&](const std::string& base64, const std::string& format) {
    return json{{"name", "test cube"}, {"mesh", {{"format", format}, {"base64", base64}}}, {"properties", properties}}.dump();
  };
  const std::string nan_mesh = "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  struct Case {
    std::string name, path, body;
    int status;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"not JSON", "/v1/plan", "{\"container_cm\": [32,", 400, ""},
      {"a JSON list", "/v1/plan", "[1, 2]", 400, ""},
      {"NaN", "/v1/plan", "{\"container_cm\": [NaN, 32, 30], \"method\": \"hm\", \"buffer\": [\"soup_can_01\"]}", 400, ""},
      {"no container", "/v1/plan", without("container_cm"), 400, "container_cm"},
      {"two sizes", "/v1/plan", with("container_cm", {32, 32}), 400, "container_cm"},
      {"a negative size", "/v1/plan", with("container_cm", {32, -32, 30}), 400, "container_cm[1]"},
      {"a size as text", "/v1/plan", with("container_cm", {32, "32", 30}), 400, "container_cm[1]"},
      {"cell of 0", "/v1/plan", with("cell_cm", 0), 400, "cell_cm"},
      {"a grid too fine", "/v1/plan", with("cell_cm", 0.1), 413, "cell_cm"},
      {"no method", "/v1/plan", without("method"), 400, "method"},
      {"unknown method", "/v1/plan", with("method", "hm2"), 400, "method"},
      {"a model path as method", "/v1/plan", with("method", "x=/etc/passwd"), 400, "method"},
      {"no buffer", "/v1/plan", without("buffer"), 400, "buffer"},
      {"empty buffer", "/v1/plan", with("buffer", json::array()), 400, "buffer"},
      {"unknown id", "/v1/plan", with("buffer", {"soup_can_01", "no_such_object"}), 400, "buffer[1]"},
      {"an id that is a number", "/v1/plan", with("buffer", {7}), 400, "buffer[0]"},
      {"too many in the buffer", "/v1/plan", with("buffer", std::vector<std::string>(33, "soup_can_01")), 413, "buffer"},
      {"placed without rotation", "/v1/plan", with("placed", json::array({placed_no_rotation})), 400, "placed[0].quaternion_wxyz"},
      {"placed with a zero rotation", "/v1/plan", with("placed", json::array({placed_zero_rotation})), 400, "placed[0].quaternion_wxyz"},
      {"placed far away", "/v1/plan", with("placed", json::array({placed_far})), 400, "placed[0].translation_m"},
      {"placed and a heightmap", "/v1/plan", [&] { json j = plan; j["placed"] = json::array({placed_ok}); j["heightmap_m"] = json::array(); return j.dump(); }(), 400, "heightmap_m"},
      {"a heightmap of the wrong shape", "/v1/plan", with("heightmap_m", {{0.0, 0.0}}), 400, "heightmap_m"},
      {"a typo in a field", "/v1/plan", with("contaner_cm", {32, 32, 30}), 400, "contaner_cm"},
      {"unknown safety", "/v1/plan", with("safety", "soft"), 400, "safety"},
      {"broken rules", "/v1/plan", with("rules", {{"format", "x"}}), 400, "rules"},
      {"a depth of 9", "/v1/plan", with("lookahead_depth", 9), 400, "lookahead_depth"},
      {"pack: sequence of 0", "/v1/pack", json{{"method", "hm"}, {"sequence_length", 0}}.dump(), 400, "sequence_length"},
      {"pack: negative seed", "/v1/pack", json{{"method", "hm"}, {"seed", -1}}.dump(), 400, "seed"},
      {"pack: unknown subset", "/v1/pack", json{{"method", "hm"}, {"subset", "garage"}}.dump(), 400, "subset"},
      {"pack: unknown physics", "/v1/pack", json{{"method", "hm"}, {"physics", "mujoco"}}.dump(), 400, "physics"},
      {"object: unknown catalog id", "/v1/objects", json{{"catalog_id", "nope"}}.dump(), 400, "catalog_id"},
      {"object: not base64", "/v1/objects", object("!!!!", "obj"), 400, "mesh.base64"},
      {"object: unknown format", "/v1/objects", object(cube, "fbx"), 400, "mesh"},
      {"object: NaN vertices", "/v1/objects", object(base64_encode(nan_mesh.data(), nan_mesh.size()), "obj"), 400, "mesh"},
      {"object: no properties", "/v1/objects", json{{"name", "x"}, {"mesh", {{"format", "obj"}, {"base64", cube}}}}.dump(), 400, "properties"},
      {"object: a bad id", "/v1/objects", [&] { json j = json::parse(object(cube, "obj")); j["id"] = "../x"; return j.dump(); }(), 400, "id"},
      {"object: a taken id", "/v1/objects", [&] { json j = json::parse(object(cube, "obj")); j["id"] = "soup_can_01"; return j.dump(); }(), 409, "id"},
      {"unknown path", "/v1/plans", plan.dump(), 404, ""},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const Reply reply = shared_service().handle("POST", c.path, c.body);
    EXPECT_EQ(reply.status, c.status) << reply.body.dump();
    EXPECT_EQ(reply.body["status"], "error");
    EXPECT_EQ(reply.body["error"]["field"], c.field) << reply.body.dump();
    EXPECT_FALSE(reply.body["error"]["message"].get<std::string>().empty());
  }
  EXPECT_EQ(shared_service().handle("GET", "/v1/plan", "").status, 405);
  EXPECT_EQ(shared_service().handle("GET", "/v1/health", "").status, 200);
}

TEST(Service, ARegisteredMeshIsPlannedWith) {
  PlanningService service(builtin(), untimed());
  const std::string obj = geometry::to_obj_text(test::box_mesh({0.10, 0.06, 0.04}));
  const json request = {{"id", "client_box"},
                        {"name", "cardboard box of tea"},
                        {"mesh", {{"format", "obj"}, {"base64", base64_encode(obj.data(), obj.size())}}},
                        {"properties",
                         {{"soft", false}, {"sharp", false}, {"fragile", false}, {"density_level", 1}, {"medicine", false}, {"edible", true},
                          {"household_chemical", false}, {"ignition", false}, {"flammable", false}}}};
  const Reply registered = post(service, "/v1/objects", request);
  ASSERT_EQ(registered.status, 200) << registered.body.dump();
  EXPECT_EQ(registered.body["id"], "client_box");
  EXPECT_EQ(post(service, "/v1/objects", request).status, 409);  // once only
  EXPECT_EQ(service.health().body["objects"], builtin().size() + 1);
  const Reply reply = post(service, "/v1/plan", {{"container_cm", {32, 32, 30}}, {"method", "hm"}, {"buffer", {"client_box"}}});
  ASSERT_EQ(reply.status, 200) << reply.body.dump();
  EXPECT_EQ(reply.body["object"], "client_box");
  // Alone in an empty box, a 4 cm thick box lies flat on the floor.
  EXPECT_NEAR(reply.body["placement"]["z_m"].get<double>(), 0.0, 1e-9);
  const Reply by_id = post(service, "/v1/objects", {{"catalog_id", "soup_can_01"}});
  EXPECT_EQ(by_id.status, 200);
  EXPECT_EQ(by_id.body["registered"], false);
}

TEST(Service, ARequestPastTheTimeLimitGetsAFiveOhThree) {
  ServiceConfig config;
  config.limits.time_limit_s = 0.001;
  PlanningService service(builtin(), config);
  const Reply reply = post(service, "/v1/pack", {{"method", "hm"}, {"subset", "kitchen"}, {"sequence_length", 20}});
  EXPECT_EQ(reply.status, 503);
  EXPECT_EQ(reply.body["error"]["kind"], "timeout");
  EXPECT_EQ(service.handle("GET", "/v1/health", "").status, 200);
  // The abandoned pack still finishes; wait for it, so that it does not outlive the test. Its
  // model build takes minutes under the sanitizers on a busy machine, so the wait is bounded
  // only a little below the test's own timeout (600 s).
  for (int i = 0; i < 5000 && service.health().body["requests_overdue"] != 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(service.health().body["requests_overdue"], 0);
}

TEST(HttpServer, ServesJsonAndRefusesAnOversizedBody) {
  ServiceConfig config = untimed();
  config.limits.max_body_bytes = 4096;
  PlanningService service(builtin(), config);
  HttpConfig http;
  http.port = 0;
  http.threads = 2;
  HttpServer server(service, http);
  const int port = server.bind();
  std::thread serving([&] { server.serve(); });
  struct StopOnExit {  // also when an assertion returns early
    HttpServer& server;
    std::thread& serving;
    ~StopOnExit() {
      server.stop();
      if (serving.joinable()) serving.join();
    }
  } stop_on_exit{server, serving};
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(600);  // the first plan builds the model: slow under the sanitizers
  const auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(health->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(json::parse(health->body)["status"], "ok");
  const auto plan = client.Post("/v1/plan", json{{"container_cm", {32, 32, 30}}, {"method", "hm"}, {"buffer", {"soup_can_01"}}}.dump(), "application/json");
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 200);
  EXPECT_EQ(json::parse(plan->body)["object"], "soup_can_01");
  const auto big = client.Post("/v1/plan", std::string(10000, ' '), "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_EQ(json::parse(big->body)["error"]["kind"], "too_large");
  const auto missing = client.Get("/nothing/here");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(json::parse(missing->body)["status"], "error");
  server.stop();
  serving.join();
  EXPECT_GE(server.requests(), 4u);
}

}  // namespace
}  // namespace opapack::service

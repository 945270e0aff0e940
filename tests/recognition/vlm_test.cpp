// The VLM backend against a small server on loopback that replays recorded answers.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "opapack/core/error.hpp"
#include "opapack/recognition/vlm_backend.hpp"
#include "test_support.hpp"

// Last: httplib pulls in <resolv.h>, whose `res` macro breaks headers included after it (Eigen).
#define CPPHTTPLIB_OPENSSL_SUPPORT
#include <httplib.h>

namespace opapack::recognition {
namespace {

const char* kGood = R"({"reasoning": "outer ceramic, hollow", "outer_material": "ceramic", "inner_material": "air", "soft": false,
  "sharp": false, "fragile": true, "density_level": 2, "medicine": false, "edible": false, "household_chemical": false,
  "ignition": false, "flammable": false})";

std::string completion(const std::string& content) {
  return nlohmann::json({{"choices", {{{"message", {{"role", "assistant"}, {"content", content}}}}}}}).dump();
}

// Serves POST /v1/chat/completions with the next scripted reply; counts requests.
class ReplayServer {
 public:
  struct Reply {
    int status;
    std::string body;
    int delay_ms = 0;
  };
  explicit ReplayServer(std::vector<Reply> replies) : replies_(std::move(replies)) {
    server_.Post("/v1/chat/completions", [this](const httplib::Request& request, httplib::Response& response) {
      last_request_ = request.body;
      const std::size_t k = std::min(requests_++, replies_.size() - 1);
      if (replies_[k].delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(replies_[k].delay_ms));
      response.status = replies_[k].status;
      response.set_content(replies_[k].body, "application/json");
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
  }
  ~ReplayServer() {
    server_.stop();
    thread_.join();
  }
  std::string endpoint() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }
  std::size_t requests() const { return requests_; }
  const std::string& last_request() const { return last_request_; }

 private:
  std::vector<Reply> replies_;
  httplib::Server server_;
  int port_ = 0;
  std::thread thread_;
  std::atomic<std::size_t> requests_{0};
  std::string last_request_;
};

VlmConfig config_for(const ReplayServer& server) {
  VlmConfig c;
  c.endpoint = server.endpoint();
  c.model = "replay";
  c.timeout_s = 0.5;
  c.retries = 1;
  return c;
}

std::vector<LabelledExample> examples() {
  LabelledExample knife{"steel knife", {}};
  knife.properties.sharp = true;
  knife.properties.density_level = 5;
  knife.properties.outer_material = knife.properties.inner_material = "steel";
  return {knife};
}

TEST(Vlm, AGoodAnswerIsValidatedAndCached) {
  test::TempDir dir;
  ReplayServer server({{200, completion(kGood)}});
  VlmConfig c = config_for(server);
  c.cache_dir = dir.path();
  const VlmRecognizer vlm(c, examples());
  const Recognition r = vlm.recognize({"ceramic mug", 12, 8, 10});
  EXPECT_TRUE(r.properties.fragile);
  EXPECT_EQ(r.properties.outer_material, "ceramic");
  EXPECT_EQ(r.rationale, "outer ceramic, hollow");
  // The prompt carries the definitions, the example and the object, and asks for JSON.
  const auto sent = nlohmann::json::parse(server.last_request());
  EXPECT_EQ(sent["model"], "replay");
  EXPECT_EQ(sent["response_format"]["type"], "json_object");
  EXPECT_NE(sent.dump().find("first name the outer and inner material"), std::string::npos);
  EXPECT_NE(sent.dump().find("steel knife"), std::string::npos);
  EXPECT_NE(sent.dump().find("ceramic mug (12 x 8 x 10 cm)"), std::string::npos);
  // The offline chain's reading travels with the name as evidence.
  EXPECT_NE(sent.dump().find("Evidence: material word ceramic"), std::string::npos) << sent.dump();
  // Asked again: served from the cache, no request.
  EXPECT_TRUE(vlm.recognize({"ceramic mug", 12, 8, 10}).properties.fragile);
  EXPECT_EQ(server.requests(), 1u);
}

std::string error_of(const std::function<void()>& f, ErrorKind* kind = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (kind) *kind = e.kind();
    return e.what();
  }
  return "";
}

TEST(Vlm, MalformedAndPartialAnswersGetClearErrors) {
  ReplayServer bad_json({{200, completion("{not json")}});
  EXPECT_EQ(error_of([&] { VlmRecognizer(config_for(bad_json), {}).recognize({"mug"}); }), "VLM answer for 'mug': not valid JSON");
  ReplayServer partial({{200, completion(R"({"outer_material": "glass", "inner_material": "air", "soft": false})")}});
  EXPECT_EQ(error_of([&] { VlmRecognizer(config_for(partial), {}).recognize({"mug"}); }), "VLM answer for 'mug': field 'sharp' is missing");
  ReplayServer wrong_type({{200, completion(std::string(kGood).replace(std::string(kGood).find("\"sharp\": false"), 14, "\"sharp\": \"no\""))}});
  EXPECT_EQ(error_of([&] { VlmRecognizer(config_for(wrong_type), {}).recognize({"mug"}); }),
            "VLM answer for 'mug': field 'sharp' value \"no\" is not true or false");
  // Found by fuzzing: a number past double's range escaped the parser as an internal error.
  EXPECT_EQ(error_of([] { parse_vlm_answer(R"({"density_level": 8888e88888844})", "mug"); }), "VLM answer for 'mug': not valid JSON");
  ReplayServer huge_body({{200, "{\"id\": 1e999}"}});
  ErrorKind kind{};
  EXPECT_EQ(error_of([&] { VlmRecognizer(config_for(huge_body), {}).recognize({"mug"}); }, &kind), "VLM answer for 'mug': response body is not JSON");
  EXPECT_EQ(kind, ErrorKind::kInput);
  ReplayServer no_choices({{200, "{\"id\": 1}"}});
  EXPECT_EQ(error_of([&] { VlmRecognizer(config_for(no_choices), {}).recognize({"mug"}); }), "VLM answer for 'mug': no choices[0].message.content");
}

TEST(Vlm, RefusalsAreClearErrorsAndOpenMaterialsAreKept) {
  // OpenAI-style: no content, a refusal field.
  ReplayServer refusing(
      {{200, nlohmann::json({{"choices", {{{"message", {{"role", "assistant"}, {"content", nullptr}, {"refusal", "I can't help with that."}}}}}}}).dump()}});
  EXPECT_EQ(error_of([&] { VlmRecognizer(config_for(refusing), {}).recognize({"mug"}); }),
            "VLM answer for 'mug': the model refused: I can't help with that.");
  // Prose instead of the JSON asked for.
  ReplayServer apologising({{200, completion("I'm sorry, but I cannot label this object.")}});
  EXPECT_EQ(error_of([&] { VlmRecognizer(config_for(apologising), {}).recognize({"mug"}); }),
            "VLM answer for 'mug': the model refused: I'm sorry, but I cannot label this object.");
  // A material outside the table is accepted and kept as given.
  std::string aluminium = kGood;
  aluminium.replace(aluminium.find("\"outer_material\": \"ceramic\""), 27, "\"outer_material\": \"aluminium\"");
  ReplayServer open({{200, completion(aluminium)}});
  EXPECT_EQ(VlmRecognizer(config_for(open), {}).recognize({"mug"}).properties.outer_material, "aluminium");
}

TEST(Vlm, RetriesServerErrorsAndGivesUpAfterTimeouts) {
  ReplayServer flaky({{500, "oops"}, {200, completion(kGood)}});
  EXPECT_TRUE(VlmRecognizer(config_for(flaky), {}).recognize({"mug"}).properties.fragile);
  EXPECT_EQ(flaky.requests(), 2u);
  ReplayServer down({{500, "oops"}});
  ErrorKind kind{};
  EXPECT_NE(error_of([&] { VlmRecognizer(config_for(down), {}).recognize({"mug"}); }, &kind).find("HTTP 500 after 2 attempts for 'mug'"),
            std::string::npos);
  EXPECT_EQ(kind, ErrorKind::kUnavailable);
  ReplayServer slow({{200, completion(kGood), 1500}});
  EXPECT_NE(error_of([&] { VlmRecognizer(config_for(slow), {}).recognize({"mug"}); }).find("after 2 attempts"), std::string::npos);
}

TEST(Vlm, ConfigurationIsChecked) {
  VlmConfig c;
  c.endpoint = "ftp://x";
  c.model = "m";
  EXPECT_THROW(c.validate(), Error);
  c.endpoint = "http://127.0.0.1:1/v1";
  c.model = "";
  EXPECT_THROW(c.validate(), Error);
}

}  // namespace
}  // namespace opapack::recognition

#include "opapack/recognition/vlm_backend.hpp"

#define CPPHTTPLIB_OPENSSL_SUPPORT
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/properties/properties_io.hpp"
#include "opapack/recognition/name_parser.hpp"

namespace opapack::recognition {
namespace {

using nlohmann::json;

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : text) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

// The guide, condensed: what each property means, the material table, the reasoning order.
const char* kInstructions =
    "You label objects for a packing robot. Reason in this order: first name the outer and inner material "
    "(preferably from: air, bread, biscuit, wood, cardboard, wax, water, fruits, synthetic, paper, plastic, glass, "
    "clay, ceramic, steel; another material name is allowed, then judge it as its nearest table material), then "
    "read fragility and the density level from the material table "
    "(air 0; bread, biscuit, wood, cardboard 1; wax, water, fruits, synthetic, paper, plastic 2; glass, clay 3; "
    "ceramic 4; steel 5; fragile: bread, biscuit, wax, fruits, glass, clay, ceramic; density level = the level of "
    "the material that has the mass: the contents of a container, the shell of a hollow object, 1 for soft objects "
    "that are mostly air), then decide the rest. A name 'X of Y' is Y in X: the contents decide edible, "
    "flammable, chemical and medicine. The user message gives the parsed name and WordNet's reading of what the "
    "object is, as evidence. soft: deforms or bruises under a hand "
    "(fruit, bread, sponges, textiles, inflated balls, candles). sharp: an edge or point that cuts or punctures, "
    "or a hard pointed or edged tool (knives, scissors, forks, screws, nails, screwdrivers, drills, saws, hammers, "
    "graters). fragile: breaks, cracks or spoils under weight. medicine: pharmaceutical or medical products. "
    "edible: food or drink for people (not pet food). household_chemical: cleaning and maintenance chemicals, "
    "paints, glues, solvents, fuels. ignition: makes a flame or spark (lighters, matches, candles). flammable: "
    "catches fire readily (alcohol, aerosols, cooking oil, solvents, candles, matches). Answer with one JSON "
    "object with the keys reasoning, outer_material, inner_material, soft, sharp, fragile, density_level, "
    "medicine, edible, household_chemical, ignition, flammable (booleans as true/false, density_level 0-5).";

}  // namespace

void VlmConfig::validate() const {
  if (endpoint.rfind("http://", 0) != 0 && endpoint.rfind("https://", 0) != 0) {
    throw_usage("VLM endpoint '" + endpoint + "' must start with http:// or https://");
  }
  if (model.empty()) throw_usage("VLM model name is empty (pass --model)");
  if (!(timeout_s > 0) || timeout_s > 600) throw_usage("VLM timeout " + std::to_string(timeout_s) + " s must be in (0, 600]");
  if (retries < 0 || retries > 10) throw_usage("VLM retries " + std::to_string(retries) + " must be in 0..10");
}

VlmRecognizer::VlmRecognizer(VlmConfig config, std::vector<LabelledExample> examples)
    : config_(std::move(config)), examples_(std::move(examples)) {
  config_.validate();
  load_lexicon();
}

std::string VlmRecognizer::prompt(const ObjectDescription& object) const {
  // The 3 examples sharing the most words with the name, as in the paper's retrieval step.
  const ParsedName parsed = parse_name(object.name);
  std::vector<std::pair<int, const LabelledExample*>> ranked;
  for (const auto& e : examples_) {
    const ParsedName other = parse_name(e.name);
    int common = 0;
    for (const auto& t : parsed.tokens) common += std::count(other.tokens.begin(), other.tokens.end(), t) > 0 ? 1 : 0;
    ranked.emplace_back(-common, &e);
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  json messages = json::array();
  messages.push_back({{"role", "system"}, {"content", kInstructions}});
  for (std::size_t k = 0; k < std::min<std::size_t>(3, ranked.size()); ++k) {
    messages.push_back({{"role", "user"}, {"content", "Object: " + ranked[k].second->name}});
    messages.push_back({{"role", "assistant"}, {"content", properties::to_json(ranked[k].second->properties).dump()}});
  }
  std::ostringstream what;
  what << "Object: " << object.name;
  if (object.length_cm > 0) what << " (" << object.length_cm << " x " << object.width_cm << " x " << object.height_cm << " cm)";
  what << "\nEvidence: " << name_evidence(object.name);
  messages.push_back({{"role", "user"}, {"content", what.str()}});
  return json({{"model", config_.model}, {"temperature", 0}, {"response_format", {{"type", "json_object"}}}, {"messages", messages}}).dump();
}

Recognition parse_vlm_answer(const std::string& content, const std::string& name) {
  const std::string source = "VLM answer for '" + name + "'";
  json j;
  try {
    j = json::parse(content);
  } catch (const json::exception&) {  // a syntax error, or a number too large (found by fuzzing)
    // A refusal written as prose ("I'm sorry, I can't ...") rather than the JSON asked for.
    const std::string start = content.substr(0, 80);
    if (start.find("sorry") != std::string::npos || start.find("can't") != std::string::npos ||
        start.find("cannot") != std::string::npos) {
      throw_input(source, "the model refused: " + start);
    }
    throw_input(source, "not valid JSON");
  }
  if (!j.is_object()) throw_input(source, "not a JSON object");
  Recognition r;
  for (auto flag : properties::kAllFlags) {
    const std::string key(properties::flag_name(flag));
    if (!j.contains(key)) throw_input(source, "field '" + key + "' is missing");
    if (!j[key].is_boolean()) throw_input(source, "field '" + key + "' value " + j[key].dump() + " is not true or false");
    r.properties.set(flag, j[key].get<bool>());
  }
  if (!j.contains("density_level")) throw_input(source, "field 'density_level' is missing");
  const auto density_level = json_whole_number(j["density_level"], 0, properties::kMaxDensityLevel);
  if (!density_level) throw_input(source, "field 'density_level' value " + j["density_level"].dump() + " is not an integer in 0..5");
  r.properties.density_level = static_cast<int>(*density_level);
  for (const char* key : {"outer_material", "inner_material"}) {
    if (!j.contains(key) || !j[key].is_string()) throw_input(source, std::string("field '") + key + "' is missing");
  }
  r.properties.outer_material = j["outer_material"].get<std::string>();
  r.properties.inner_material = j["inner_material"].get<std::string>();
  properties::validate(r.properties, source);
  r.rationale = j.value("reasoning", std::string("(no reasoning given)"));
  r.confidence = 0.9;
  return r;
}

Recognition VlmRecognizer::recognize(const ObjectDescription& object) const {
  const std::string body = prompt(object);
  const std::filesystem::path cached =
      config_.cache_dir.empty() ? std::filesystem::path() : config_.cache_dir / (std::to_string(fnv1a(body)) + ".json");
  if (!cached.empty() && std::filesystem::exists(cached)) return parse_vlm_answer(read_text_file(cached), object.name);

  // Split "http://host:port/v1" into the client's base and the request path.
  const std::size_t scheme = config_.endpoint.find("://") + 3;
  const std::size_t slash = config_.endpoint.find('/', scheme);
  const std::string base = slash == std::string::npos ? config_.endpoint : config_.endpoint.substr(0, slash);
  std::string path = slash == std::string::npos ? "" : config_.endpoint.substr(slash);
  while (!path.empty() && path.back() == '/') path.pop_back();
  path += "/chat/completions";
  httplib::Client client(base);
  const auto seconds = static_cast<time_t>(config_.timeout_s);
  const auto micros = static_cast<time_t>((config_.timeout_s - static_cast<double>(seconds)) * 1e6);
  client.set_connection_timeout(seconds, micros);
  client.set_read_timeout(seconds, micros);
  client.set_write_timeout(seconds, micros);
  httplib::Headers headers;
  if (const char* key = std::getenv(config_.api_key_env.c_str()); key != nullptr && *key != '\0') {
    headers.emplace("Authorization", std::string("Bearer ") + key);
  }
  std::string failure;
  for (int attempt = 0; attempt <= config_.retries; ++attempt) {
    if (attempt > 0) std::this_thread::sleep_for(std::chrono::milliseconds(200 * attempt));
    const auto res = client.Post(path, headers, body, "application/json");
    if (!res) {
      failure = "no answer (" + httplib::to_string(res.error()) + ")";
      continue;
    }
    if (res->status >= 500) {
      failure = "HTTP " + std::to_string(res->status);
      continue;
    }
    if (res->status != 200) throw_unavailable(config_.endpoint, "HTTP " + std::to_string(res->status) + " for '" + object.name + "'");
    json reply;
    try {
      reply = json::parse(res->body);
    } catch (const json::exception&) {  // as for the answer itself: a number too large is not a parse_error
      throw_input("VLM answer for '" + object.name + "'", "response body is not JSON");
    }
    if (!reply.contains("choices") || !reply["choices"].is_array() || reply["choices"].empty() ||
        !reply["choices"][0].contains("message") || !reply["choices"][0]["message"].is_object()) {
      throw_input("VLM answer for '" + object.name + "'", "no choices[0].message.content");
    }
    const json& message = reply["choices"][0]["message"];
    // OpenAI-style refusals come as message.refusal, with no content to parse.
    if (message.contains("refusal") && message["refusal"].is_string() && !message["refusal"].get<std::string>().empty()) {
      throw_input("VLM answer for '" + object.name + "'", "the model refused: " + message["refusal"].get<std::string>());
    }
    if (!message.contains("content") || !message["content"].is_string()) {
      throw_input("VLM answer for '" + object.name + "'", "no choices[0].message.content");
    }
    const std::string content = reply["choices"][0]["message"]["content"].get<std::string>();
    Recognition r = parse_vlm_answer(content, object.name);  // validate before caching
    if (!cached.empty()) write_text_file_atomic(cached, content);
    return r;
  }
  throw_unavailable(config_.endpoint, failure + " after " + std::to_string(config_.retries + 1) + " attempts for '" + object.name + "'");
}

}  // namespace opapack::recognition

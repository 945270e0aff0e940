// docs/service.md's OpenAPI description against the server: every operation's example request
// is answered with 200, and the reply fits the documented schema.
#include <gtest/gtest.h>

#include "opapack/catalog/catalog.hpp"
#include "opapack/service/service.hpp"
#include "test_support.hpp"

namespace opapack::service {
namespace {
using nlohmann::json;

json openapi_block() {
  const std::string doc = test::read_file(std::filesystem::path(OPAPACK_SOURCE_DIR) / "docs" / "service.md");
  const std::string fence = "```json openapi\n";
  const auto begin = doc.find(fence);
  EXPECT_NE(begin, std::string::npos) << "docs/service.md has no ```json openapi block";
  const auto end = doc.find("\n```", begin + fence.size());
  return json::parse(doc.substr(begin + fence.size(), end - begin - fence.size()));
}

const json& resolve(const json& spec, const json& schema) {
  if (!schema.contains("$ref")) return schema;
  std::string ref = schema["$ref"];  // "#/components/schemas/Name"
  return resolve(spec, spec.at(json::json_pointer(ref.substr(1))));
}

// The subset of JSON Schema the description uses: type, enum, required, properties, items,
// minItems and maxItems.
void expect_fits(const json& spec, const json& schema_or_ref, const json& value, const std::string& path) {
  const json& schema = resolve(spec, schema_or_ref);
  if (schema.contains("type")) {
    const std::string type = schema["type"];
    const bool fits = (type == "object" && value.is_object()) || (type == "array" && value.is_array()) || (type == "string" && value.is_string()) ||
                      (type == "integer" && value.is_number_integer()) || (type == "number" && value.is_number()) ||
                      (type == "boolean" && value.is_boolean());
    ASSERT_TRUE(fits) << path << ": " << value.dump().substr(0, 200) << " is not " << type;
  }
  if (schema.contains("enum")) {
    const auto& options = schema["enum"];
    EXPECT_NE(std::find(options.begin(), options.end(), value), options.end()) << path << ": " << value << " is not one of " << options;
  }
  if (schema.contains("required")) {
    for (const auto& key : schema["required"]) EXPECT_TRUE(value.contains(key)) << path << " lacks '" << key.get<std::string>() << "'";
  }
  if (schema.contains("properties") && value.is_object()) {
    for (const auto& [key, sub] : schema["properties"].items()) {
      if (value.contains(key)) expect_fits(spec, sub, value[key], path + "." + key);
    }
  }
  if (value.is_array()) {
    if (schema.contains("minItems")) {
      EXPECT_GE(value.size(), schema["minItems"].get<std::size_t>()) << path;
    }
    if (schema.contains("maxItems")) {
      EXPECT_LE(value.size(), schema["maxItems"].get<std::size_t>()) << path;
    }
    if (schema.contains("items")) {
      for (std::size_t i = 0; i < value.size(); ++i) expect_fits(spec, schema["items"], value[i], path + "[" + std::to_string(i) + "]");
    }
  }
}

TEST(ServiceDocs, OpenApiMatchesTheServer) {
  const json spec = openapi_block();
  EXPECT_EQ(spec["openapi"].get<std::string>().substr(0, 2), "3.");
  ServiceConfig config;
  config.limits.time_limit_s = 3600;  // the limit has its own test; sanitized model builds are slow
  PlanningService service(catalog::builtin_catalog(), config);
  int operations = 0;
  for (const auto& [path, item] : spec["paths"].items()) {
    for (const auto& [verb, operation] : item.items()) {
      SCOPED_TRACE(verb + " " + path);
      ++operations;
      std::string body;
      if (operation.contains("requestBody")) {
        const auto& content = operation["requestBody"]["content"]["application/json"];
        ASSERT_TRUE(content.contains("example")) << "every request body has an example";
        expect_fits(spec, content["schema"], content["example"], "example");
        body = content["example"].dump();
      }
      std::string upper = verb;
      for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      const Reply reply = service.handle(upper, path, body);
      ASSERT_EQ(reply.status, 200) << reply.body.dump();
      expect_fits(spec, operation["responses"]["200"]["content"]["application/json"]["schema"], reply.body, "reply");
      // A malformed request gets the documented error body wherever a body is taken.
      if (!body.empty()) {
        const Reply error = service.handle(upper, path, "{");
        EXPECT_EQ(error.status, 400);
        expect_fits(spec, spec["components"]["schemas"]["Error"], error.body, "error");
      }
    }
  }
  EXPECT_EQ(operations, 4);
}

}  // namespace
}  // namespace opapack::service

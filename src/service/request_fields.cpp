#include "request_fields.hpp"

#include <cmath>
#include <optional>

#include <fmt/format.h>

namespace opapack::service {
using nlohmann::json;

namespace {

std::string member_path(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }

// A value as it was sent, shortened: messages quote it without echoing a whole mesh.
std::string quoted(const json& value) {
  std::string text = value.dump();
  return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

}  // namespace

void throw_field(const std::string& field, const std::string& message) { throw RequestError(400, "invalid_field", field, message); }

json parse_object(const std::string& body) {
  json j;
  try {
    j = json::parse(body);
  } catch (const json::parse_error& e) {
    throw RequestError(400, "bad_json", "", fmt::format("the body is not JSON (at byte {})", e.byte));
  }
  if (!j.is_object()) throw RequestError(400, "bad_json", "", "the body is " + std::string(j.type_name()) + ", not a JSON object");
  return j;
}

void check_known_fields(const json& object, std::initializer_list<const char*> known, const std::string& where) {
  for (const auto& [key, value] : object.items()) {
    bool found = false;
    std::string list;
    for (const char* name : known) {
      found = found || key == name;
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    if (!found) throw_field(member_path(where, key), "unknown field '" + key + "' (known: " + list + ")");
  }
}

const json& required(const json& object, const std::string& key, const std::string& where) {
  const auto found = object.find(key);
  if (found == object.end()) throw RequestError(400, "missing_field", member_path(where, key), "field '" + member_path(where, key) + "' is missing");
  return *found;
}

std::string string_field(const json& value, const std::string& field) {
  if (!value.is_string() || value.get<std::string>().empty()) throw_field(field, "field '" + field + "' value " + quoted(value) + " is not a non-empty string");
  return value.get<std::string>();
}

double number_field(const json& value, const std::string& field) {
  if (!value.is_number()) throw_field(field, "field '" + field + "' value " + quoted(value) + " is not a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw_field(field, "field '" + field + "' value " + quoted(value) + " is not finite");
  return x;
}

long long integer_field(const json& value, const std::string& field, long long min, long long max) {
  std::optional<long long> x;
  if (value.is_number_unsigned()) {
    const auto u = value.get<unsigned long long>();
    if (u <= static_cast<unsigned long long>(max)) x = static_cast<long long>(u);
  } else if (value.is_number_integer()) {
    x = value.get<long long>();
  } else if (value.is_number_float()) {
    const double d = value.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9e15) x = static_cast<long long>(d);
  }
  if (!x || *x < min || *x > max) throw_field(field, fmt::format("field '{}' value {} is not a whole number in {}..{}", field, quoted(value), min, max));
  return *x;
}

std::vector<double> numbers_field(const json& value, const std::string& field, std::size_t n) {
  if (!value.is_array() || value.size() != n) throw_field(field, fmt::format("field '{}' value {} is not a list of {} numbers", field, quoted(value), n));
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(number_field(value[i], fmt::format("{}[{}]", field, i)));
  return out;
}

const json& array_field(const json& value, const std::string& field, std::size_t max) {
  if (!value.is_array()) throw_field(field, "field '" + field + "' value " + quoted(value) + " is not a list");
  if (value.size() > max) throw RequestError(413, "too_large", field, fmt::format("field '{}' holds {} entries, more than the limit of {}", field, value.size(), max));
  return value;
}

Eigen::Isometry3d pose_field(const json& object, const std::string& where) {
  if (!object.is_object()) throw_field(where, "field '" + where + "' value " + quoted(object) + " is not an object");
  const auto t = numbers_field(required(object, "translation_m", where), member_path(where, "translation_m"), 3);
  const auto q = numbers_field(required(object, "quaternion_wxyz", where), member_path(where, "quaternion_wxyz"), 4);
  Eigen::Quaterniond rotation(q[0], q[1], q[2], q[3]);
  const double norm = rotation.norm();
  if (!(norm > 1e-6) || !std::isfinite(norm)) throw_field(member_path(where, "quaternion_wxyz"), "field '" + member_path(where, "quaternion_wxyz") + "' is not a rotation (its norm is 0)");
  rotation.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return pose;
}

}  // namespace opapack::service

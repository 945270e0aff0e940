#pragma once
// Reading request bodies: every value is checked where it is read, and a bad one raises a
// RequestError that names its JSON path, so that the reply can say which field is at fault.

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace opapack::service {

/// A request that cannot be served: the reply's status, error kind, field path and message.
struct RequestError : std::runtime_error {
  RequestError(int status_code, std::string error_kind, std::string field_path, const std::string& message)
      : std::runtime_error(message), status(status_code), kind(std::move(error_kind)), field(std::move(field_path)) {}
  int status;
  std::string kind;
  std::string field;
};

/// A 400 invalid_field error at `field`.
[[noreturn]] void throw_field(const std::string& field, const std::string& message);

/// The body as a JSON object. @throws RequestError (400 bad_json) naming the byte at fault.
nlohmann::json parse_object(const std::string& body);
/// @throws RequestError for a key of `object` outside `known`.
void check_known_fields(const nlohmann::json& object, std::initializer_list<const char*> known, const std::string& where = "");

/// The member `key` of `object`, which must be there. @throws RequestError naming it.
const nlohmann::json& required(const nlohmann::json& object, const std::string& key, const std::string& where = "");
/// A string member, non-empty. @throws RequestError.
std::string string_field(const nlohmann::json& value, const std::string& field);
/// A finite number. @throws RequestError (NaN and infinity are written as null or strings in JSON).
double number_field(const nlohmann::json& value, const std::string& field);
/// A whole number in [min, max]. @throws RequestError.
long long integer_field(const nlohmann::json& value, const std::string& field, long long min, long long max);
/// An array of exactly `n` finite numbers. @throws RequestError.
std::vector<double> numbers_field(const nlohmann::json& value, const std::string& field, std::size_t n);
/// An array of at most `max` elements. @throws RequestError (413 too_large beyond `max`).
const nlohmann::json& array_field(const nlohmann::json& value, const std::string& field, std::size_t max);

/// A pose {"translation_m": [x, y, z], "quaternion_wxyz": [w, x, y, z]} (the quaternion is
/// normalised; a zero one is an error). @throws RequestError.
Eigen::Isometry3d pose_field(const nlohmann::json& object, const std::string& where);

}  // namespace opapack::service

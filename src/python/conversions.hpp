#pragma once
// What the Python module's parts share: opapack's errors as Python exceptions, JSON values as
// Python objects, the shared catalog, and keyword arguments read into a run configuration, each
// checked with an error that names the keyword and the value.

#include <cstdint>
#include <initializer_list>
#include <vector>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "opapack/catalog/catalog.hpp"
#include "opapack/eval/evaluation.hpp"

namespace opapack::python {
namespace py = pybind11;

/// Translates opapack::Error into the classes of opapack._errors (UsageError, InputError, ...).
void register_error_translator();

/// The Python value json.loads would give for `value` (NaN is written as None).
py::object to_python(const nlohmann::json& value);
/// A JSON-able Python value (dicts, lists, strings, numbers, booleans, None) as JSON.
/// @throws Error(kUsage) naming `what` when it is not JSON-able.
nlohmann::json to_json(py::handle value, const std::string& what);

/// The Python Catalog class's state: a catalog shared by every Env, pack and policy made from it.
struct CatalogHandle {
  std::shared_ptr<const catalog::Catalog> catalog;
};
/// The built-in catalog with the data home's imports, loaded once per process (the GIL must be
/// held; it is released while loading).
std::shared_ptr<const catalog::Catalog> default_catalog();
/// `value` as a Catalog (None: default_catalog()). @throws Error(kUsage) naming `function`.
std::shared_ptr<const catalog::Catalog> catalog_argument(py::handle value, const std::string& function);

/// Reads keyword arguments of `function`, one at a time, naming the function, keyword and value
/// in every error. A keyword outside `known` is an error that lists the known ones.
class Keywords {
 public:
  Keywords(std::string function, const py::dict& kwargs, const std::vector<std::string>& known);
  bool has(const char* key) const;
  py::object get(const char* key) const;
  std::uint64_t whole(const char* key, std::uint64_t min, std::uint64_t max) const;
  double number(const char* key) const;
  std::string text(const char* key) const;
  bool flag(const char* key) const;
  /// Exactly `n` finite numbers (a tuple, a list or a numpy array).
  std::vector<double> numbers(const char* key, std::size_t n) const;
  [[noreturn]] void fail(const char* key, const std::string& message) const;

 private:
  std::string function_;
  py::dict values_;
};

/// The run keywords of pack, evaluate and Env (docs/python.md): subset, seed, sequence_length,
/// buffer, physics, friction, restitution, settle, container_cm, cell_cm, close_cm, safety,
/// lookahead_depth, lookahead_width, safety_margin_cm, boxes, box_assignment, rules, models.
/// Those present are applied to `run` (whose other fields keep the CLI's defaults), then the
/// whole configuration is validated.
void apply_run_keywords(const Keywords& keywords, eval::RunConfig& run);
/// The names apply_run_keywords reads, followed by `others`.
std::vector<std::string> run_keywords(std::initializer_list<const char*> others);

}  // namespace opapack::python

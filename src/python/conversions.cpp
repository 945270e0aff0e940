#include "conversions.hpp"

#include <cmath>
#include <limits>
#include <mutex>

#include <fmt/format.h>

#include "opapack/catalog/catalog.hpp"
#include "opapack/core/error.hpp"
#include "opapack/packing/rules.hpp"

namespace opapack::python {

void register_error_translator() {
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const Error& e) {
      const char* type = "InternalError";
      switch (e.kind()) {
        case ErrorKind::kUsage: type = "UsageError"; break;
        case ErrorKind::kInput: type = "InputError"; break;
        case ErrorKind::kOutput: type = "OutputError"; break;
        case ErrorKind::kUnavailable: type = "UnavailableError"; break;
        case ErrorKind::kInternal: type = "InternalError"; break;
      }
      const py::object error_type = py::module_::import("opapack._errors").attr(type);
      PyErr_SetString(error_type.ptr(), e.what());
    }
  });
}

py::object to_python(const nlohmann::json& value) { return py::module_::import("json").attr("loads")(value.dump()); }

nlohmann::json to_json(py::handle value, const std::string& what) {
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(value, py::arg("allow_nan") = false).cast<std::string>();
  } catch (const py::error_already_set& e) {
    throw_usage(what + " is not JSON data: " + std::string(e.what()).substr(0, 200));
  }
  return nlohmann::json::parse(text);
}

std::shared_ptr<const catalog::Catalog> default_catalog() {
  static std::mutex mutex;
  static std::shared_ptr<const catalog::Catalog> loaded;
  // The lock is taken without the GIL and let go before the GIL is taken back, so a second
  // thread waiting for the lock never holds the GIL the first one needs.
  const py::gil_scoped_release release;
  const std::lock_guard lock(mutex);
  if (!loaded) loaded = std::make_shared<const catalog::Catalog>(catalog::load_default_catalog());
  return loaded;
}

std::shared_ptr<const catalog::Catalog> catalog_argument(py::handle value, const std::string& function) {
  if (value.is_none()) return default_catalog();
  try {
    return value.cast<const CatalogHandle&>().catalog;
  } catch (const py::cast_error&) {
    throw_usage(function + ": catalog=" + py::repr(value).cast<std::string>() + " is not an opapack.Catalog");
  }
}

Keywords::Keywords(std::string function, const py::dict& kwargs, const std::vector<std::string>& known) : function_(std::move(function)) {
  for (const auto& [key, value] : kwargs) {
    if (!py::isinstance<py::str>(key)) throw_usage(function_ + ": the key " + py::repr(key).cast<std::string>() + " is not a string");
    const std::string name = key.cast<std::string>();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw_usage(function_ + ": unknown keyword '" + name + "' (known: " + list + ")");
    }
    if (!value.is_none()) values_[key] = value;  // None means "the default"
  }
}

bool Keywords::has(const char* key) const { return values_.contains(key); }

py::object Keywords::get(const char* key) const { return values_[key]; }

void Keywords::fail(const char* key, const std::string& message) const {
  std::string value = py::repr(get(key)).cast<std::string>();
  if (value.size() > 80) value = value.substr(0, 77) + "...";
  throw_usage(function_ + ": " + key + "=" + value + " " + message);
}

std::uint64_t Keywords::whole(const char* key, std::uint64_t min, std::uint64_t max) const {
  const py::object value = get(key);
  const auto out_of_range = [&] { fail(key, fmt::format("is not a whole number in {}..{}", min, max)); };
  if (py::isinstance<py::bool_>(value) || PyIndex_Check(value.ptr()) == 0) out_of_range();
  const auto index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!index) throw py::error_already_set();
  if (PyObject_RichCompareBool(index.ptr(), py::int_(0).ptr(), Py_LT) == 1) out_of_range();
  const unsigned long long whole = PyLong_AsUnsignedLongLong(index.ptr());
  if (PyErr_Occurred() != nullptr) {
    PyErr_Clear();
    out_of_range();
  }
  if (whole < min || whole > max) out_of_range();
  return whole;
}

double Keywords::number(const char* key) const {
  const py::object value = get(key);
  if (py::isinstance<py::bool_>(value) || PyNumber_Check(value.ptr()) == 0 || py::isinstance<py::str>(value)) fail(key, "is not a number");
  const double number = value.cast<double>();
  if (!std::isfinite(number)) fail(key, "is not a finite number");
  return number;
}

std::string Keywords::text(const char* key) const {
  const py::object value = get(key);
  if (!py::isinstance<py::str>(value)) fail(key, "is not a string");
  return value.cast<std::string>();
}

bool Keywords::flag(const char* key) const {
  const py::object value = get(key);
  if (!py::isinstance<py::bool_>(value)) fail(key, "is not True or False");
  return value.cast<bool>();
}

std::vector<double> Keywords::numbers(const char* key, std::size_t n) const {
  const py::object value = get(key);
  const std::string expected = fmt::format("is not {} finite numbers", n);
  if (py::isinstance<py::str>(value) || PySequence_Check(value.ptr()) == 0 || py::len(value) != n) fail(key, expected);
  std::vector<double> out;
  for (const auto item : value) {
    if (py::isinstance<py::bool_>(item) || PyNumber_Check(item.ptr()) == 0) fail(key, expected);
    out.push_back(item.cast<double>());
    if (!std::isfinite(out.back())) fail(key, expected);
  }
  return out;
}

std::vector<std::string> run_keywords(std::initializer_list<const char*> others) {
  std::vector<std::string> out = {"subset",       "seed",     "sequence_length", "buffer",          "physics",          "friction",
                                  "restitution",  "settle",   "container_cm",    "cell_cm",         "close_cm",         "safety",
                                  "lookahead_depth", "lookahead_width", "safety_margin_cm", "boxes", "box_assignment", "rules", "models"};
  out.insert(out.end(), others.begin(), others.end());
  return out;
}

void apply_run_keywords(const Keywords& k, eval::RunConfig& run) {
  constexpr auto kMax = std::numeric_limits<std::uint64_t>::max();
  if (k.has("subset")) run.subset = k.text("subset");
  if (k.has("seed")) run.seed = k.whole("seed", 0, kMax);
  if (k.has("sequence_length")) run.sequence_length = k.whole("sequence_length", 1, 100000);
  if (k.has("buffer")) run.episode.buffer_size = k.whole("buffer", 1, 100);
  if (k.has("physics")) run.physics = k.text("physics");
  if (k.has("friction")) run.physics_parameters.friction = k.number("friction");
  if (k.has("restitution")) run.physics_parameters.restitution = k.number("restitution");
  if (k.has("settle")) run.physics_parameters.settle = k.text("settle");
  if (k.has("container_cm")) {
    const auto cm = k.numbers("container_cm", 3);
    run.container.width_m = cm[0] / 100, run.container.length_m = cm[1] / 100, run.container.height_m = cm[2] / 100;
  }
  if (k.has("cell_cm")) run.container.cell_m = k.number("cell_cm") / 100;
  if (k.has("close_cm")) {
    const double cm = k.number("close_cm");
    if (!(cm > 0)) k.fail("close_cm", "is not positive");
    run.metrics.close_distance_m = cm / 100;
  }
  if (k.has("safety")) run.safety = k.text("safety");
  if (k.has("lookahead_depth")) run.safety_options.lookahead_depth = static_cast<int>(k.whole("lookahead_depth", 1, 4));
  if (k.has("lookahead_width")) run.safety_options.lookahead_width = static_cast<int>(k.whole("lookahead_width", 1, 16));
  if (k.has("safety_margin_cm")) run.safety_options.margin_m = k.number("safety_margin_cm") / 100;
  if (k.has("boxes")) {
    if (py::isinstance<py::str>(k.get("boxes"))) {
      if (k.text("boxes") != "auto") k.fail("boxes", "is not a count >= 1 or 'auto'");
      run.boxes_auto = true;
    } else {
      run.max_boxes = k.whole("boxes", 1, 1000);
    }
  }
  if (k.has("box_assignment")) {
    const std::string assignment = k.text("box_assignment");
    if (assignment == "first") {
      run.box_assignment = packing::BoxAssignment::kFirstBox;
    } else if (assignment == "hungarian") {
      run.box_assignment = packing::BoxAssignment::kHungarian;
    } else {
      k.fail("box_assignment", "is not 'first' or 'hungarian'");
    }
  }
  if (k.has("rules")) {
    const py::object rules = k.get("rules");
    if (py::isinstance<py::dict>(rules)) {
      run.rules = packing::parse_rules(to_json(rules, "rules"), "rules");
    } else {
      run.rules_file = py::module_::import("os").attr("fspath")(rules).cast<std::string>();
      run.rules = packing::load_rules(run.rules_file);
    }
  }
  if (k.has("models")) run.models_dir = py::module_::import("os").attr("fspath")(k.get("models")).cast<std::string>();
  run.cache_dir = catalog::data_home() / "cache";  // where the CLI keeps its orientation maps
  run.validate();
}

}  // namespace opapack::python

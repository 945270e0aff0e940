// The Python module opapack._opapack (docs/python.md): the catalog, pack, evaluate and
// recognize over the modules' public API. The environment and planners are in environment.cpp.
#include <map>
#include <mutex>
#include <tuple>
#include <utility>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "conversions.hpp"
#include "environment_bindings.hpp"
#include "opapack/catalog/catalog_io.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/paths.hpp"
#include "opapack/core/version.hpp"
#include "opapack/eval/evaluation.hpp"
#include "opapack/properties/properties_io.hpp"
#include "opapack/recognition/labelling.hpp"
#include "opapack/recognition/recognizer.hpp"

namespace opapack::python {
namespace {

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "mesh vertices are viewed as an [n, 3] array");
static_assert(sizeof(std::array<int, 3>) == 3 * sizeof(int), "mesh faces are viewed as an [m, 3] array");

std::size_t index_of(const catalog::Catalog& catalog, const std::string& id) {
  const catalog::CatalogObject* object = catalog.find(id);
  if (object == nullptr) throw py::key_error("unknown object id '" + id + "'");
  return static_cast<std::size_t>(object - catalog.objects().data());
}

std::vector<std::size_t> subset_or_all(const catalog::Catalog& catalog, const py::object& subset) {
  if (!subset.is_none()) return catalog.subset_indices(subset.cast<std::string>());
  std::vector<std::size_t> all(catalog.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

// A read-only view of `count` rows of three `T` at `data`, kept alive by `owner`.
template <typename T>
py::array row_view(const T* data, std::size_t count, const py::object& owner) {
  py::array_t<T> view({static_cast<py::ssize_t>(count), py::ssize_t{3}}, {py::ssize_t{3 * sizeof(T)}, py::ssize_t{sizeof(T)}}, data, owner);
  view.attr("setflags")(py::arg("write") = false);
  return view;
}

void bind_catalog(py::module_& m) {
  py::class_<CatalogHandle>(m, "Catalog", R"(The objects opapack packs: ids, names, properties, meshes.

Catalog() is the built-in catalog with the data home's imports (as the opapack command loads
it), shared by every call that is given no catalog. Catalog(files=[...]) adds catalog files
(.json or .csv). Catalog.load(path) reads one catalog file alone.)")
      .def(py::init([](const py::object& files) {
             if (files.is_none()) return CatalogHandle{default_catalog()};
             std::vector<std::filesystem::path> extra;
             for (const auto file : files) extra.emplace_back(py::module_::import("os").attr("fspath")(file).cast<std::string>());
             const py::gil_scoped_release release;
             return CatalogHandle{std::make_shared<const catalog::Catalog>(catalog::load_default_catalog(extra))};
           }),
           py::arg("files") = py::none())
      .def_static(
          "load",
          [](const py::object& path) {
            const std::filesystem::path file = py::module_::import("os").attr("fspath")(path).cast<std::string>();
            const py::gil_scoped_release release;
            return CatalogHandle{std::make_shared<const catalog::Catalog>(catalog::load_catalog_file(file))};
          },
          py::arg("path"), "The objects of one catalog file (.json or .csv), without the built-in ones.")
      .def("__len__", [](const CatalogHandle& c) { return c.catalog->size(); })
      .def("__contains__", [](const CatalogHandle& c, const std::string& id) { return c.catalog->find(id) != nullptr; })
      .def(
          "__getitem__",
          [](const CatalogHandle& c, const std::string& id) {
            return to_python(catalog::object_detail_json(c.catalog->objects()[index_of(*c.catalog, id)]));
          },
          py::arg("id"), "One object as `opapack catalog show --json` gives it. Raises KeyError for an unknown id.")
      .def(
          "ids",
          [](const CatalogHandle& c, const py::object& subset) {
            std::vector<std::string> ids;
            for (const std::size_t i : subset_or_all(*c.catalog, subset)) ids.push_back(c.catalog->objects()[i].id);
            return ids;
          },
          py::arg("subset") = py::none(), "Object ids, of one subset or all. \"all\" is the paper's three subsets.")
      .def(
          "list",
          [](const CatalogHandle& c, const py::object& subset) {
            nlohmann::json out = nlohmann::json::array();
            for (const std::size_t i : subset_or_all(*c.catalog, subset)) out.push_back(catalog::object_summary_json(c.catalog->objects()[i]));
            return to_python(out);
          },
          py::arg("subset") = py::none(), "Objects as `opapack catalog list --json` gives them (dicts).")
      .def("subsets", [](const CatalogHandle& c) { return c.catalog->subset_counts(); }, "Subset names and their object counts.")
      .def(
          "mesh",
          [](const py::object& self, const std::string& id) {
            const auto& c = self.cast<const CatalogHandle&>();
            const auto& mesh = c.catalog->objects()[index_of(*c.catalog, id)].mesh;
            py::dict out;
            out["vertices"] = row_view(reinterpret_cast<const double*>(mesh.vertices.data()), mesh.vertices.size(), self);
            out["faces"] = row_view(reinterpret_cast<const int*>(mesh.faces.data()), mesh.faces.size(), self);
            return out;
          },
          py::arg("id"),
          "The object's mesh: vertices [n, 3] float64 (metres, object frame) and faces [m, 3] int32 (counter-clockwise "
          "seen from outside), read-only views of the catalog's own arrays.");
}

py::object pack(const std::string& method, const py::kwargs& kwargs) {
  const Keywords keywords("pack", kwargs, run_keywords({"catalog"}));
  eval::RunConfig run;
  apply_run_keywords(keywords, run);
  const auto catalog = catalog_argument(keywords.has("catalog") ? keywords.get("catalog") : py::none(), "pack");
  nlohmann::json result;
  {
    const py::gil_scoped_release release;
    result = eval::pack_json(*catalog, eval::run_pack(*catalog, run, method));
  }
  return to_python(result);
}

py::object evaluate(const py::object& methods, const py::kwargs& kwargs) {
  const Keywords keywords("evaluate", kwargs, run_keywords({"catalog", "sequences", "workers", "audit_avoidance", "progress"}));
  eval::EvalConfig config;
  apply_run_keywords(keywords, config.run);
  if (!methods.is_none()) {
    if (py::isinstance<py::str>(methods)) throw_usage("evaluate: methods='" + methods.cast<std::string>() + "' is one string; give a list of method names");
    config.methods = methods.cast<std::vector<std::string>>();
  }
  if (keywords.has("sequences")) config.sequences = keywords.whole("sequences", 1, 1000000);
  if (keywords.has("workers")) config.workers = keywords.whole("workers", 0, 256);
  if (keywords.has("audit_avoidance")) config.audit_avoidance = keywords.flag("audit_avoidance");
  config.progress = keywords.has("progress") && keywords.flag("progress");
  const auto catalog = catalog_argument(keywords.has("catalog") ? keywords.get("catalog") : py::none(), "evaluate");
  nlohmann::json report;
  {
    const py::gil_scoped_release release;
    report = eval::report_json(eval::run_evaluation(*catalog, config));
  }
  return to_python(report);
}

// The offline recogniser of each option set, built once: it reads the labelled examples and
// their WordNet senses.
const recognition::OfflineRecognizer& offline_recognizer(const recognition::OfflineOptions& options) {
  static std::mutex mutex;
  static std::map<std::pair<bool, bool>, std::unique_ptr<recognition::OfflineRecognizer>> made;
  const std::lock_guard lock(mutex);
  auto& slot = made[{options.retrieval, options.materials_first}];
  if (!slot) slot = std::make_unique<recognition::OfflineRecognizer>(recognition::load_examples(recognition::default_examples()), options);
  return *slot;
}

recognition::ObjectDescription description(py::handle item, std::size_t index) {
  const std::string where = "recognize: objects[" + std::to_string(index) + "]";
  if (py::isinstance<py::str>(item)) return {item.cast<std::string>()};
  if (!py::isinstance<py::dict>(item)) throw_usage(where + " is not a name or a dict with 'name' and sizes in cm");
  const auto row = item.cast<py::dict>();
  const Keywords k(where, row, {"name", "length_cm", "width_cm", "height_cm", "mass_kg"});
  if (!k.has("name")) throw_usage(where + " has no 'name'");
  recognition::ObjectDescription d{k.text("name")};
  const auto size = [&](const char* key, double& out) {
    if (!k.has(key)) return;
    out = k.number(key);
    if (!(out > 0) || out > recognition::kMaxSizeCm) k.fail(key, "is not a size in (0, 500] cm");
  };
  size("length_cm", d.length_cm);
  size("width_cm", d.width_cm);
  size("height_cm", d.height_cm);
  if (k.has("mass_kg")) {
    d.mass_kg = k.number("mass_kg");
    if (!(*d.mass_kg > 0)) k.fail("mass_kg", "is not positive");
  }
  return d;
}

py::object recognize(const py::object& objects, bool retrieval, bool materials_first) {
  const bool one = py::isinstance<py::str>(objects) || py::isinstance<py::dict>(objects);
  std::vector<recognition::ObjectDescription> descriptions;
  if (one) {
    descriptions.push_back(description(objects, 0));
  } else {
    std::size_t i = 0;
    for (const auto item : objects) descriptions.push_back(description(item, i++));
  }
  nlohmann::json out = nlohmann::json::array();
  {
    const py::gil_scoped_release release;
    const auto& recognizer = offline_recognizer({retrieval, materials_first});
    for (const auto& d : descriptions) {
      const auto answer = recognizer.recognize(d);
      out.push_back({{"name", d.name}, {"properties", properties::to_json(answer.properties)}, {"confidence", answer.confidence},
                     {"rationale", answer.rationale}});
    }
  }
  return one ? to_python(out.front()) : to_python(out);
}

}  // namespace
}  // namespace opapack::python

PYBIND11_MODULE(_opapack, m) {
  namespace py = pybind11;
  using namespace opapack::python;
  m.doc() = "opapack's C++ core; import the opapack package, not this module.";
  register_error_translator();
  // The exit code of each error kind, from core's table, for the classes of opapack._errors.
  py::dict exit_codes;
  for (const auto& [kind, name] : {std::pair{opapack::ErrorKind::kUsage, "usage"}, std::pair{opapack::ErrorKind::kInput, "input"},
                                   std::pair{opapack::ErrorKind::kOutput, "output"}, std::pair{opapack::ErrorKind::kUnavailable, "unavailable"},
                                   std::pair{opapack::ErrorKind::kInternal, "internal"}}) {
    exit_codes[name] = opapack::exit_code(kind);
  }
  m.attr("exit_codes") = exit_codes;
  m.attr("__version__") = opapack::version();
  m.attr("commit") = opapack::git_commit();
  m.def(
      "_set_share_hint", [](const std::string& folder) { opapack::set_share_hint(folder); }, py::arg("folder"),
      "Where this copy's data and models are (share/opapack); the package sets it on import.");
  m.def("methods", &opapack::eval::available_methods, "The method names pack, evaluate and Planner take, heuristics first.");
  bind_catalog(m);
  m.def("pack", &pack, py::arg("method") = "hm",
        R"(Packs sequence 0 of a seeded run with one method: the result `opapack pack --out` writes, as a dict.

Keywords (the CLI's options, in snake case; None means the default): subset, seed,
sequence_length, buffer, physics, friction, restitution, settle, container_cm, cell_cm,
close_cm, safety, lookahead_depth, lookahead_width, safety_margin_cm, boxes, box_assignment,
rules (a file or a dict), models, catalog. Raises UsageError or InputError naming the keyword.)");
  m.def("evaluate", &evaluate, py::arg("methods") = py::none(),
        R"(Runs several methods on the same seeded sequences: the report `opapack eval --out` writes, as a dict.

Keywords: those of pack, and sequences (200), workers (0: one per core), audit_avoidance, progress.)");
  m.def("recognize", &recognize, py::arg("objects"), py::kw_only(), py::arg("retrieval") = true, py::arg("materials_first") = true,
        R"(Labels objects' properties offline, as `opapack recognize` does.

objects: a name, a dict {name, length_cm, width_cm, height_cm, mass_kg} (sizes optional), or a
list of them. Returns one dict {name, properties, confidence, rationale} per object (one dict
for one object).)");
  bind_environment(m);
}

#include "environment_bindings.hpp"

#include <atomic>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "conversions.hpp"
#include "opapack/core/error.hpp"
#include "opapack/eval/evaluation.hpp"
#include "opapack/learning/environment.hpp"

namespace opapack::python {
namespace {

using learning::Environment;

constexpr int kPropertyCount = 9;  // soft, sharp, fragile, density level, medicine, edible, chemical, ignition, flammable

std::atomic<std::uint64_t> next_environment_id{1};

struct PyEnv {
  std::uint64_t id = next_environment_id++;
  std::shared_ptr<const catalog::Catalog> catalog;
  eval::RunConfig run;
  std::unique_ptr<Environment> env;
  std::size_t next_sequence = 0;  ///< eval's sequence index the next reset() without a seed packs
  std::optional<std::size_t> sequence_index;  ///< of the episode under way; none for a sequence the caller gave
  std::mutex mutex;  ///< one call at a time works on the environment while the GIL is released
  std::vector<py::object> id_strings;  ///< per catalog index (sized with the catalog), made on first use: info() lists the buffer's ids at every step
};

struct PyPlanner {
  std::string method;
  eval::RunConfig run;  ///< models and safety; d_close and rules come from the environment
  std::unique_ptr<packing::Policy> policy;
  std::uint64_t env_id = 0, episode = 0;  ///< what the policy was made and reset for
  std::mutex mutex;
};

// For arrays that the caller fills whole.
template <typename T>
py::array_t<T> uninitialized(std::initializer_list<py::ssize_t> shape) {
  return py::array_t<T>{std::vector<py::ssize_t>(shape)};
}

template <typename T>
py::array_t<T> zeros(std::initializer_list<py::ssize_t> shape) {
  py::array_t<T> a = uninitialized<T>(shape);
  std::memset(a.mutable_data(), 0, static_cast<std::size_t>(a.nbytes()));
  return a;
}

std::string id_of(const PyEnv& e, std::size_t catalog_index) { return e.catalog->objects()[catalog_index].id; }

// Copies: the environment rewrites its arrays at every step, so views would change under the caller.
py::dict observation(const PyEnv& e) {
  const Environment& env = *e.env;
  const auto& obs = env.observation();
  const auto& config = env.model().config();
  const py::ssize_t nx = config.nx(), ny = config.ny(), k = static_cast<py::ssize_t>(env.options().buffer_size);
  const std::size_t cells = config.cells();
  const auto h = static_cast<float>(config.height_m);
  const auto& table = env.table();
  const py::ssize_t points = table.points;

  auto hc = uninitialized<float>({nx, ny});
  std::memcpy(hc.mutable_data(), env.state().heightmap().data(), cells * sizeof(float));
  auto hg = uninitialized<float>({nx, ny});
  float* const hg_data = hg.mutable_data();
  for (std::size_t c = 0; c < cells; ++c) hg_data[c] = obs.maps[cells + c] * h;
  auto hd = uninitialized<float>({k, nx, ny});
  float* const hd_data = hd.mutable_data();
  const std::size_t filled_slots = std::min(obs.count, static_cast<std::size_t>(k));
  std::memset(hd_data + filled_slots * cells, 0, (static_cast<std::size_t>(k) - filled_slots) * cells * sizeof(float));
  auto props = zeros<float>({k, kPropertyCount});
  auto mask = zeros<std::uint8_t>({k});
  auto fits = zeros<std::uint8_t>({k});
  auto summary = zeros<float>({k, learning::kSummary});
  auto shape = zeros<float>({k, points, 3});
  const auto& buffer = env.state().buffer();
  const float* const avoidance = env.avoidance().data();
  for (std::size_t slot = 0; slot < filled_slots; ++slot) {
    for (std::size_t c = 0; c < cells; ++c) hd_data[slot * cells + c] = avoidance[slot * cells + c] * h;
    const auto& p = e.catalog->objects()[buffer[slot].object].properties;
    const float values[kPropertyCount] = {float(p.soft),      float(p.sharp),  float(p.fragile),
                                          static_cast<float>(p.density_level), float(p.medicine), float(p.edible),
                                          float(p.household_chemical), float(p.ignition), float(p.flammable)};
    std::memcpy(props.mutable_data() + slot * kPropertyCount, values, sizeof(values));
    mask.mutable_data()[slot] = 1;
    fits.mutable_data()[slot] = obs.fits[slot];
    std::memcpy(summary.mutable_data() + slot * learning::kSummary, obs.summary.data() + slot * learning::kSummary, learning::kSummary * sizeof(float));
    const auto row = static_cast<std::size_t>(obs.object_rows[slot]);
    const std::size_t floats = static_cast<std::size_t>(points) * 3;
    std::memcpy(shape.mutable_data() + slot * floats, table.surface_points.data() + row * floats, floats * sizeof(float));
  }
  py::dict out;
  out["H_C"] = hc;
  out["H_G"] = hg;
  out["H_D"] = hd;
  out["properties"] = props;
  out["buffer_mask"] = mask;
  out["fits"] = fits;
  out["fit_summary"] = summary;
  out["shape_points"] = shape;
  return out;
}

py::dict candidates(const Environment& env) {
  const auto& set = env.candidates();
  const auto n = static_cast<py::ssize_t>(set.size());
  const double cell = env.model().config().cell_m;
  auto slot = uninitialized<std::int64_t>({n});
  auto orientation = uninitialized<std::int64_t>({n});
  auto cells = uninitialized<std::int64_t>({n, 2});
  auto z = uninitialized<float>({n});
  auto position = uninitialized<float>({n, 3});
  std::int64_t* const slot_data = slot.mutable_data();
  std::int64_t* const orientation_data = orientation.mutable_data();
  std::int64_t* const cell_data = cells.mutable_data();
  float* const z_data = z.mutable_data();
  float* const position_data = position.mutable_data();
  for (std::size_t i = 0; i < set.size(); ++i) {
    const auto& p = set.placements[i];
    slot_data[i] = static_cast<std::int64_t>(set.slots[i]);
    orientation_data[i] = p.orientation;
    cell_data[2 * i] = p.x;
    cell_data[2 * i + 1] = p.y;
    z_data[i] = p.z_m;
    position_data[3 * i] = static_cast<float>(p.x * cell);
    position_data[3 * i + 1] = static_cast<float>(p.y * cell);
    position_data[3 * i + 2] = p.z_m;
  }
  py::dict out;
  out["slot"] = slot;
  out["orientation"] = orientation;
  out["cell"] = cells;
  out["z_m"] = z;
  out["position_m"] = position;
  return out;
}

py::dict candidate_features(PyEnv& e) {
  std::vector<float> pose, place;
  {
    const py::gil_scoped_release release;
    const std::lock_guard lock(e.mutex);
    const auto& features = e.env->candidate_features();
    pose = features.pose;
    place = features.place;
  }
  const auto n = static_cast<py::ssize_t>(pose.size() / learning::kPose);
  auto pose_array = zeros<float>({n, learning::kPose});
  auto place_array = zeros<float>({n, learning::kPlace});
  if (n > 0) {
    std::memcpy(pose_array.mutable_data(), pose.data(), pose.size() * sizeof(float));
    std::memcpy(place_array.mutable_data(), place.data(), place.size() * sizeof(float));
  }
  py::dict out;
  out["pose"] = pose_array;
  out["place"] = place_array;
  return out;
}

py::dict info(PyEnv& e) {
  const Environment& env = *e.env;
  py::list buffer;
  for (const auto& entry : env.state().buffer()) {
    py::object& id = e.id_strings[entry.object];
    if (!id) id = py::str(id_of(e, entry.object));
    buffer.append(id);
  }
  py::dict out;
  out["candidates"] = candidates(env);
  out["buffer"] = buffer;
  out["steps"] = env.steps();
  out["close_pairs"] = env.close_pairs();
  out["sequence_index"] = e.sequence_index ? py::object(py::int_(*e.sequence_index)) : py::object(py::none());
  return out;
}

py::tuple reset(PyEnv& e, const py::object& seed, const py::object& options) {
  std::vector<std::size_t> sequence;
  if (!options.is_none()) {
    if (!py::isinstance<py::dict>(options)) throw_usage("Env.reset: options=" + py::repr(options).cast<std::string>() + " is not a dict");
    const Keywords k("Env.reset: options", options.cast<py::dict>(), {"sequence"});
    if (k.has("sequence")) {
      const py::object ids = k.get("sequence");
      if (py::isinstance<py::str>(ids)) k.fail("sequence", "is one string; give a list of object ids");
      std::size_t i = 0;
      for (const auto id : ids) {
        const catalog::CatalogObject* object = py::isinstance<py::str>(id) ? e.catalog->find(id.cast<std::string>()) : nullptr;
        if (object == nullptr || !e.env->model().has(static_cast<std::size_t>(object - e.catalog->objects().data()))) {
          throw_usage("Env.reset: options['sequence'][" + std::to_string(i) + "]=" + py::repr(id).cast<std::string>() +
                      " is not an object id of subset '" + e.run.subset + "'");
        }
        sequence.push_back(static_cast<std::size_t>(object - e.catalog->objects().data()));
        ++i;
      }
      if (sequence.empty()) k.fail("sequence", "is empty");
    }
  }
  if (!seed.is_none()) {
    e.run.seed = Keywords("Env.reset", py::dict(py::arg("seed") = seed), {"seed"}).whole("seed", 0, std::numeric_limits<std::uint64_t>::max());
    e.next_sequence = 0;
  }
  const bool drawn = sequence.empty();
  if (drawn) sequence = eval::make_run_sequence(*e.catalog, e.run, e.next_sequence);
  {
    const py::gil_scoped_release release;
    const std::lock_guard lock(e.mutex);
    e.env->reset(std::move(sequence));
    e.sequence_index = drawn ? std::optional<std::size_t>(e.next_sequence++) : std::nullopt;
  }
  return py::make_tuple(observation(e), info(e));
}

py::tuple step(PyEnv& e, const py::handle& action) {
  constexpr auto kMax = std::numeric_limits<std::uint64_t>::max();
  learning::EnvironmentStep result;
  if (!py::isinstance<py::bool_>(action) && PyIndex_Check(action.ptr()) != 0) {
    // A plain int that fits is read directly; anything else takes the checked path, which names the bad value.
    std::size_t index = 0;
    bool read = false;
    if (PyLong_CheckExact(action.ptr())) {
      index = PyLong_AsUnsignedLongLong(action.ptr());
      read = PyErr_Occurred() == nullptr;
      if (!read) PyErr_Clear();
    }
    if (!read) index = Keywords("Env.step", py::dict(py::arg("action") = action), {"action"}).whole("action", 0, kMax);
    const py::gil_scoped_release release;
    const std::lock_guard lock(e.mutex);
    result = e.env->step(index);
  } else if ((py::isinstance<py::tuple>(action) || py::isinstance<py::list>(action)) && py::len(action) == 4) {
    std::array<long long, 4> v{};
    const char* names[4] = {"slot", "orientation", "x", "y"};
    for (std::size_t i = 0; i < 4; ++i) {
      const py::dict one;
      one[names[i]] = action[py::int_(i)];
      v[i] = static_cast<long long>(Keywords("Env.step", one, {names[i]}).whole(names[i], 0, 1u << 20));
    }
    const py::gil_scoped_release release;
    const std::lock_guard lock(e.mutex);
    result = e.env->step(static_cast<std::size_t>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]), static_cast<int>(v[3]));
  } else {
    throw_usage("Env.step: action=" + py::repr(action).cast<std::string>() +
                " is neither an index into info['candidates'] nor a (slot, orientation, x, y) placement");
  }
  py::dict step_info = info(e);
  py::dict terms;
  terms["compactness"] = result.reward.compactness;
  terms["fragility"] = -result.reward.fragility;
  terms["avoidance"] = -result.reward.avoidance;
  step_info["reward_terms"] = terms;
  step_info["fragile_loaded"] = result.reward.fragile_loaded;
  step_info["avoidance_broken"] = result.reward.avoidance_broken;
  step_info["fallen"] = result.outcome.fallen;
  step_info["moved"] = result.outcome.moved;
  return py::make_tuple(observation(e), result.reward.total(), result.terminated, false, step_info);
}

py::dict space(std::initializer_list<py::ssize_t> shape, const char* dtype, double low, double high, const char* meaning) {
  py::dict d;
  d["shape"] = py::tuple(py::cast(std::vector<py::ssize_t>(shape)));
  d["dtype"] = dtype;
  d["low"] = low;
  d["high"] = high;
  d["description"] = meaning;
  return d;
}

py::dict observation_space(const PyEnv& e) {
  const auto& config = e.env->model().config();
  const py::ssize_t nx = config.nx(), ny = config.ny(), k = static_cast<py::ssize_t>(e.env->options().buffer_size);
  const double h = config.height_m;
  py::dict out;
  out["H_C"] = space({nx, ny}, "float32", 0, h, "container heightmap, metres above the floor, [x, y]");
  out["H_G"] = space({nx, ny}, "float32", 0, h, "top of the highest packed fragile object per cell, metres (0: none)");
  out["H_D"] = space({k, nx, ny}, "float32", 0, h, "per buffer slot: top of the highest packed object it must avoid per cell, metres");
  out["properties"] = space({k, kPropertyCount}, "float32", 0, 5,
                            "per slot: soft, sharp, fragile, density level (0..5), medicine, edible, household chemical, ignition, flammable");
  out["buffer_mask"] = space({k}, "uint8", 0, 1, "1 where the slot holds an object");
  out["fits"] = space({k}, "uint8", 0, 1, "1 where the slot's object fits somewhere in the container");
  out["fit_summary"] = space({k, learning::kSummary}, "float32", 0, 1, "per slot: the learned policies' fit summary (docs/learning.md)");
  out["shape_points"] = space({k, e.env->table().points, 3}, "float32", -1, 1,
                              "per slot: surface points, object frame centred on its box, divided by the container's largest side");
  return out;
}

py::dict action_space(const PyEnv& e) {
  py::dict d;
  d["type"] = "Discrete";
  d["n"] = e.env->options().buffer_size * e.env->options().max_candidates;
  d["dtype"] = "int64";
  d["description"] =
      "an index into this step's info['candidates'] (fewer than n), or a (slot, orientation, x, y) placement of a buffered object";
  return d;
}

std::unique_ptr<PyEnv> make_env(const py::kwargs& kwargs) {
  const Keywords k("Env", kwargs,
                   {"subset", "seed", "sequence_length", "buffer", "physics", "friction", "restitution", "settle", "container_cm", "cell_cm",
                    "close_cm", "rules", "reward_weights", "max_candidates", "catalog"});
  auto e = std::make_unique<PyEnv>();
  apply_run_keywords(k, e->run);
  e->catalog = catalog_argument(k.has("catalog") ? k.get("catalog") : py::none(), "Env");
  e->id_strings.resize(e->catalog->objects().size());
  learning::EnvironmentOptions options;
  options.buffer_size = e->run.episode.buffer_size;
  options.metrics = e->run.metrics;
  if (k.has("max_candidates")) options.max_candidates = k.whole("max_candidates", 1, 10000);
  if (k.has("reward_weights")) {
    const py::object weights = k.get("reward_weights");
    if (!py::isinstance<py::dict>(weights)) k.fail("reward_weights", "is not a dict of theta, lambda and beta");
    const Keywords w("Env: reward_weights", weights.cast<py::dict>(), {"theta", "lambda", "beta"});
    const auto weight = [&](const char* key, double& out) {
      if (!w.has(key)) return;
      out = w.number(key);
      if (out < 0) w.fail(key, "is not a number >= 0");
    };
    weight("theta", options.reward.theta);
    weight("lambda", options.reward.lambda);
    weight("beta", options.reward.beta);
  }
  options.validate();
  const py::gil_scoped_release release;
  e->env = std::make_unique<Environment>(eval::make_run_model(*e->catalog, e->run), eval::make_simulator(e->run.physics, e->run.physics_parameters),
                                         options);
  return e;
}

// With the GIL released and both locks held.
packing::Decision decide_unlocked(PyPlanner& p, const PyEnv& e, const Environment& env, const packing::PackingState& state) {
  if (p.env_id != e.id) {  // the environment's d_close and rules decide the policy's features
    eval::RunConfig run = p.run;
    run.metrics = e.run.metrics;
    run.rules = e.run.rules;
    p.policy = eval::make_run_policy(p.method, run);
    p.env_id = e.id;
    p.episode = 0;
  }
  if (p.episode != env.episode()) {
    p.policy->reset(env.model(), state);
    p.episode = env.episode();
  }
  return p.policy->decide(env.model(), state);
}

py::object decide(PyPlanner& p, PyEnv& e) {
  packing::Decision decision;
  {
    const py::gil_scoped_release release;
    const std::lock_guard planner_lock(p.mutex);
    const std::lock_guard env_lock(e.mutex);
    const Environment& env = *e.env;
    const packing::PackingState& state = env.state();  // throws before the first reset
    if (!env.terminated()) {
      decision = decide_unlocked(p, e, env, state);
    }
  }
  if (decision.status == packing::DecisionStatus::kNoPlacement) return py::none();
  if (const auto index = e.env->candidates().find(decision.buffer_slot, decision.placement)) return py::int_(*index);
  const auto& placement = decision.placement;
  return py::make_tuple(decision.buffer_slot, placement.orientation, placement.x, placement.y);
}

}  // namespace

void bind_environment(py::module_& m) {
  py::class_<PyEnv>(m, "Env", R"(A packing episode one step at a time, with the Gymnasium API (docs/python.md).

Env(subset="all", seed=0, container_cm=(32, 32, 30), cell_cm=1, physics="none", buffer=10,
sequence_length=100, close_cm=1, reward_weights={"theta": 10, "lambda": 20, "beta": 0.2},
max_candidates=500, rules=None, friction=None, restitution=None, settle=None, catalog=None).
Episode i after reset(seed=s) packs sequence i of `opapack eval --seed s`, so sequence 0 is
the one `opapack pack --seed s` packs.)")
      .def(py::init(&make_env))
      .def("reset", &reset, py::kw_only(), py::arg("seed") = py::none(), py::arg("options") = py::none(),
           "Starts the next sequence of the run (its first with a new `seed`), or options={'sequence': [ids]}: returns "
           "(observation, info).")
      .def("step", &step, py::arg("action"),
           "Places a candidate (an index into info['candidates']) or a (slot, orientation, x, y) placement: returns "
           "(observation, reward, terminated, truncated, info).")
      .def("candidate_features", &candidate_features,
           "The learned policies' features of this step's candidates: pose [n, 5] and place [n, 16] (docs/learning.md), "
           "computed on request.")
      .def_property_readonly("observation_space", &observation_space)
      .def_property_readonly("action_space", &action_space)
      .def_property_readonly("grid", [](const PyEnv& e) { return py::make_tuple(e.env->model().config().nx(), e.env->model().config().ny()); },
                             "Cells along x and y.")
      .def_property_readonly("cell_m", [](const PyEnv& e) { return e.env->model().config().cell_m; })
      .def_property_readonly("container_m",
                             [](const PyEnv& e) {
                               const auto& c = e.env->model().config();
                               return py::make_tuple(c.width_m, c.length_m, c.height_m);
                             })
      .def_property_readonly("unwrapped", [](const py::object& self) { return self; })
      .def_property_readonly("catalog", [](const PyEnv& e) { return CatalogHandle{e.catalog}; })
      .def(
          "sequence",
          [](const PyEnv& e) {
            std::vector<std::string> ids;
            for (const std::size_t i : e.env->state().sequence()) ids.push_back(id_of(e, i));
            return ids;
          },
          "The episode's whole object sequence (ids), the buffer's objects first.")
      .def(
          "placements",
          [](const PyEnv& e) {
            py::list out;
            for (const auto& placed : e.env->state().placed()) {
              const auto& p = placed.placement;
              py::dict d;
              d["object"] = id_of(e, p.object);
              d["orientation"] = p.orientation;
              d["cell"] = py::make_tuple(p.x, p.y);
              d["z_m"] = static_cast<double>(p.z_m);
              d["inside"] = placed.inside;
              out.append(d);
            }
            return out;
          },
          "The episode's placements so far, in order, with the fields of `opapack pack`'s placements.");

  py::class_<PyPlanner>(m, "Planner", R"(A built-in method as a policy for an Env: Planner("hm").decide(env).

Planner(method, models=None, safety="none", lookahead_depth=None, lookahead_width=None,
safety_margin_cm=None). decide(env) returns the method's action for env's current state: the
index of its choice in info['candidates'], or the (slot, orientation, x, y) placement when the
choice is not a candidate (heuristics search every cell); None when nothing fits.)")
      .def(py::init([](const std::string& method, const py::kwargs& kwargs) {
             const Keywords k("Planner", kwargs, {"models", "safety", "lookahead_depth", "lookahead_width", "safety_margin_cm"});
             auto p = std::make_unique<PyPlanner>();
             p->method = method;
             apply_run_keywords(k, p->run);
             eval::make_run_policy(method, p->run);  // an unknown method or a missing model fails here, not at decide()
             return p;
           }),
           py::arg("method"))
      .def_property_readonly("method", [](const PyPlanner& p) { return p.method; })
      .def("decide", &decide, py::arg("env"), "The method's action for env's current state (see the class).");
}

}  // namespace opapack::python

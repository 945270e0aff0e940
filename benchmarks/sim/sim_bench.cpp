// Physics costs: one fixed 1/240 s Bullet step with 40 objects in the container (target: at
// most 5 ms on one core), and the whole settle of one placement inside real episodes (target:
// at most 15 ms on the built-in catalog and 30 ms on the YCB scans), in both settle modes.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "bench_context.hpp"
#include "opapack/catalog/catalog_io.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/packing/policy.hpp"
#include "opapack/sim/bullet_simulator.hpp"

namespace opapack::sim {
namespace {

const catalog::Catalog& builtin() {
  static const catalog::Catalog c = catalog::builtin_catalog();
  return c;
}

// Hardware and stationery packs the most objects per box, so 40 fit.
const packing::PackingModel& hardware_model() {
  static const packing::PackingModel m(builtin(), packing::ContainerConfig{}, builtin().subset_indices("hardware_stationery"), 1);
  return m;
}

const packing::PackingModel& all_model() {
  static const packing::PackingModel m(builtin(), packing::ContainerConfig{}, builtin().subset_indices("all"), 1);
  return m;
}

// The 78 YCB scans with their provided convex parts; null when the meshes are absent.
const packing::PackingModel* ycb_model() {
  static const std::unique_ptr<catalog::Catalog> ycb = [] {
    const std::filesystem::path dir = OPAPACK_YCB_DIR;
    if (!std::filesystem::exists(dir)) return std::unique_ptr<catalog::Catalog>();
    return std::make_unique<catalog::Catalog>(catalog::import_ycb(dir, catalog::default_ycb_properties()));
  }();
  static const std::unique_ptr<packing::PackingModel> model =
      ycb ? std::make_unique<packing::PackingModel>(*ycb, packing::ContainerConfig{}, std::vector<std::size_t>{}, 1) : nullptr;
  return model.get();
}

BulletConfig settle_mode(bool fast) {
  BulletConfig c;
  c.freeze_at_rest = fast;
  return c;
}

// Packs with minz and physics until `count` objects are in the box (or nothing fits).
std::size_t fill(BulletSimulator& sim, packing::PackingState& state, std::size_t count) {
  auto policy = packing::make_heuristic("minz");
  policy->reset(hardware_model(), state);
  sim.reset(hardware_model(), state);
  while (state.placed().size() < count && !state.buffer().empty()) {
    const auto d = policy->decide(hardware_model(), state);
    if (d.status != packing::DecisionStatus::kPlace) break;
    sim.place(hardware_model(), state, d.placement);
    state.consume(d.buffer_slot);
  }
  return state.placed().size();
}

void BM_BulletStep40Objects(benchmark::State& state) {
  Rng rng(bench::kSeed);
  packing::PackingState packing_state(hardware_model(), packing::make_sequence(hardware_model().indices(), 200, rng));
  BulletSimulator sim;
  const std::size_t objects = fill(sim, packing_state, 40);
  for (auto _ : state) {
    state.PauseTiming();
    sim.wake_all();  // a settling step: every object simulated, none asleep or static
    state.ResumeTiming();
    sim.step();
  }
  state.counters["objects"] = static_cast<double>(objects);
  state.SetLabel("hardware_stationery, minz, settled scene");
}
BENCHMARK(BM_BulletStep40Objects)->Unit(benchmark::kMillisecond);

// Settling one placement (release, step until at rest, read back, rebuild the maps), averaged
// over whole 100-object episodes of minz; the policy's decisions are not timed.
void settle_per_placement(benchmark::State& state, const packing::PackingModel& model, bool fast, const char* label) {
  auto policy = packing::make_heuristic("minz");
  std::uint64_t seed = bench::kSeed;
  std::unique_ptr<packing::PackingState> episode;
  BulletSimulator sim(settle_mode(fast));
  auto start = [&] {
    Rng rng(seed++);
    episode = std::make_unique<packing::PackingState>(model, packing::make_sequence(model.indices(), 100, rng));
    policy->reset(model, *episode);
    sim.reset(model, *episode);
  };
  start();
  double steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto d = policy->decide(model, *episode);
    if (d.status != packing::DecisionStatus::kPlace) {
      start();
      d = policy->decide(model, *episode);
    }
    state.ResumeTiming();
    sim.place(model, *episode, d.placement);
    state.PauseTiming();
    steps += sim.last_settle_steps();
    episode->consume(d.buffer_slot);
    if (episode->buffer().empty()) start();
    state.ResumeTiming();
  }
  state.counters["steps_per_settle"] = steps / static_cast<double>(state.iterations());
  state.SetLabel(std::string(label) + (fast ? ", fast settle" : ", full settle"));
}

void BM_BulletSettlePerPlacement(benchmark::State& state) {
  settle_per_placement(state, all_model(), state.range(0) != 0, "all, minz");
}
BENCHMARK(BM_BulletSettlePerPlacement)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(400);

void BM_BulletSettlePerPlacementYcb(benchmark::State& state) {
  const packing::PackingModel* model = ycb_model();
  if (!model) {
    state.SkipWithError("YCB meshes not found");
    return;
  }
  settle_per_placement(state, *model, state.range(0) != 0, "ycb, minz");
}
BENCHMARK(BM_BulletSettlePerPlacementYcb)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(200);

}  // namespace
}  // namespace opapack::sim

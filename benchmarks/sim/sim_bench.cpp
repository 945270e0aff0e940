// Physics costs: one fixed 1/240 s Bullet step with 40 objects in the container (target: at
// most 5 ms on one core), and the whole settle of one placement inside real episodes.
#include <benchmark/benchmark.h>

#include <memory>

#include "bench_context.hpp"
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
const packing::PackingModel& model() {
  static const packing::PackingModel m(builtin(), packing::ContainerConfig{}, builtin().subset_indices("hardware_stationery"), 1);
  return m;
}

// Packs with minz and physics until `count` objects are in the box (or nothing fits).
std::size_t fill(BulletSimulator& sim, packing::PackingState& state, std::size_t count) {
  auto policy = packing::make_heuristic("minz");
  policy->reset(model(), state);
  sim.reset(model(), state);
  while (state.placed().size() < count && !state.buffer().empty()) {
    const auto d = policy->decide(model(), state);
    if (d.status != packing::DecisionStatus::kPlace) break;
    sim.place(model(), state, d.placement);
    state.consume(d.buffer_slot);
  }
  return state.placed().size();
}

void BM_BulletStep40Objects(benchmark::State& state) {
  Rng rng(bench::kSeed);
  packing::PackingState packing_state(model(), packing::make_sequence(model().indices(), 200, rng));
  BulletSimulator sim;
  const std::size_t objects = fill(sim, packing_state, 40);
  for (auto _ : state) {
    state.PauseTiming();
    sim.wake_all();  // a settling step: every object simulated, none asleep
    state.ResumeTiming();
    sim.step();
  }
  state.counters["objects"] = static_cast<double>(objects);
  state.SetLabel("hardware_stationery, minz, settled scene");
}
BENCHMARK(BM_BulletStep40Objects)->Unit(benchmark::kMillisecond);

// Settling one placement (release, step until at rest, read back, rebuild the maps), averaged
// over whole episodes; the policy's decisions are not timed.
void BM_BulletSettlePerPlacement(benchmark::State& state) {
  auto policy = packing::make_heuristic("minz");
  std::uint64_t seed = bench::kSeed;
  std::unique_ptr<packing::PackingState> episode;
  BulletSimulator sim;
  auto start = [&] {
    Rng rng(seed++);
    episode = std::make_unique<packing::PackingState>(model(), packing::make_sequence(model().indices(), 100, rng));
    policy->reset(model(), *episode);
    sim.reset(model(), *episode);
  };
  start();
  double steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto d = policy->decide(model(), *episode);
    if (d.status != packing::DecisionStatus::kPlace) {
      start();
      d = policy->decide(model(), *episode);
    }
    state.ResumeTiming();
    sim.place(model(), *episode, d.placement);
    state.PauseTiming();
    steps += sim.last_settle_steps();
    episode->consume(d.buffer_slot);
    if (episode->buffer().empty()) start();
    state.ResumeTiming();
  }
  state.counters["steps_per_settle"] = steps / static_cast<double>(state.iterations());
}
BENCHMARK(BM_BulletSettlePerPlacement)->Unit(benchmark::kMillisecond)->Iterations(200);

}  // namespace
}  // namespace opapack::sim

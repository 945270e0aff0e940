// The step-at-a-time environment (learning::Environment, the Python module's Env). Target (issue
// 21): at least 1,000 steps per second on one core with random candidate actions and no physics,
// on the default container (32 x 32 x 30 cm, 1 cm cells) and a buffer of 10, resets included.
#include <benchmark/benchmark.h>

#include "bench_context.hpp"
#include "opapack/catalog/catalog.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/learning/environment.hpp"

namespace opapack::learning {
namespace {

const catalog::Catalog& environment_catalog() {
  static const catalog::Catalog c = catalog::builtin_catalog();
  return c;
}

void BM_EnvironmentRandomStep(benchmark::State& state) {
  const auto& catalog = environment_catalog();
  const auto pool = catalog.subset_indices("all");
  static const auto model = std::make_shared<const packing::PackingModel>(catalog, packing::ContainerConfig{}, pool, 1);
  Environment env(model, std::make_unique<packing::NoPhysics>());
  Rng rng(bench::kSeed);
  env.reset(packing::make_sequence(pool, 100, rng));
  std::size_t episodes = 0;
  for (auto _ : state) {
    if (env.terminated()) {
      env.reset(packing::make_sequence(pool, 100, rng));
      ++episodes;
    }
    benchmark::DoNotOptimize(env.step(rng.uniform_index(env.candidates().size())));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["episodes"] = static_cast<double>(episodes);
}
BENCHMARK(BM_EnvironmentRandomStep)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace opapack::learning

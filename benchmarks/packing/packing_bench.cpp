// The packing hot paths: placement-height maps, candidate generation and one hm decision.
// Target (issue 2): one hm decision for a buffer of 10 on the default 32 x 32 grid in at most
// 2 ms on one core. All runs are single-threaded.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <memory>

#include "bench_context.hpp"
#include "opapack/catalog/catalog_io.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/packing/candidates.hpp"
#include "opapack/packing/offsets.hpp"
#include "opapack/packing/runner.hpp"

namespace opapack::packing {
namespace {

const catalog::Catalog& builtin() {
  static const catalog::Catalog c = catalog::builtin_catalog();
  return c;
}

const PackingModel& builtin_model() {
  static const PackingModel m(builtin(), ContainerConfig{}, {}, 1);
  return m;
}

// A state after `steps` hm placements on a seeded sequence: a realistic, partly filled box.
PackingState partly_filled(const PackingModel& model, int steps, std::uint64_t seed) {
  Rng rng(seed);
  PackingState state(model, make_sequence(model.indices(), 100, rng));
  auto policy = make_heuristic("hm");
  policy->reset(model, state);
  for (int s = 0; s < steps; ++s) {
    const Decision d = policy->decide(model, state);
    if (d.status != DecisionStatus::kPlace) break;
    state.apply(model, d.placement);
    state.consume(d.buffer_slot);
  }
  return state;
}

// z and covered-height sums over every offset of one orientation (the cereal box lying flat).
void BM_PlacementHeightMap(benchmark::State& state) {
  const PackingModel& model = builtin_model();
  const PackingState filled = partly_filled(model, 10, bench::kSeed);
  const auto object = static_cast<std::size_t>(builtin().find("cereal_box_01") - builtin().objects().data());
  const ObjectModel& om = model.object(object);
  const auto& maps = om.orientations[0].maps;
  std::vector<float> z(filled.heightmap().size()), sum(z.size());
  const CellRect range = offset_range(filled.nx(), filled.ny(), maps);
  for (auto _ : state) {
    evaluate_offsets(filled.heightmap(), filled.ny(), om.footprints[0], range, z.data(), sum.data());
    benchmark::DoNotOptimize(z.data());
  }
  state.counters["offsets"] = static_cast<double>((range.x1 - range.x0) * (range.y1 - range.y0));
  state.counters["cells"] = static_cast<double>(om.footprints[0].cells.size());
}
BENCHMARK(BM_PlacementHeightMap)->Unit(benchmark::kMicrosecond);

// Candidate placements (all orientations, at most 500) for each object of a full buffer.
void BM_Candidates(benchmark::State& state) {
  const PackingModel& model = builtin_model();
  const PackingState filled = partly_filled(model, 12, bench::kSeed);
  std::vector<Placement> out;
  std::size_t total = 0;
  for (auto _ : state) {
    for (const auto& entry : filled.buffer()) {
      generate_candidates(model, filled, entry.object, out);
      total += out.size();
    }
  }
  state.counters["candidates_per_object"] =
      static_cast<double>(total) / (static_cast<double>(state.iterations()) * static_cast<double>(filled.buffer().size()));
  state.SetLabel("buffer of " + std::to_string(filled.buffer().size()));
}
BENCHMARK(BM_Candidates)->Unit(benchmark::kMillisecond);

// One decision of a heuristic inside real episodes, buffer of 10: the decision alone is timed;
// executing it and refilling the buffer are not. Episodes restart with a new seed when done.
void run_decisions(benchmark::State& state, const PackingModel& model, const std::string& method) {
  auto policy = make_heuristic(method);
  std::uint64_t seed = bench::kSeed;
  auto start = [&] {
    Rng rng(seed++);
    auto s = std::make_unique<PackingState>(model, make_sequence(model.indices(), 100, rng));
    policy->reset(model, *s);
    return s;
  };
  auto episode = start();
  std::int64_t decisions = 0;
  for (auto _ : state) {
    const Decision d = policy->decide(model, *episode);
    ++decisions;
    state.PauseTiming();
    if (d.status == DecisionStatus::kPlace) {
      episode->apply(model, d.placement);
      episode->consume(d.buffer_slot);
    }
    if (d.status != DecisionStatus::kPlace || episode->buffer().empty()) episode = start();
    state.ResumeTiming();
  }
  state.counters["decisions"] = static_cast<double>(decisions);
}

void BM_HeuristicDecision(benchmark::State& state) {
  static const char* kMethods[] = {"firstfit", "dbl", "minz", "hm"};
  const std::string method = kMethods[state.range(0)];
  state.SetLabel(method + ", builtin all, 32x32x30 cm at 1 cm");
  run_decisions(state, builtin_model(), method);
}
BENCHMARK(BM_HeuristicDecision)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The first decision of an episode: every object's maps computed from scratch.
void BM_HmColdDecision(benchmark::State& state) {
  const PackingModel& model = builtin_model();
  const PackingState filled = partly_filled(model, 10, bench::kSeed);
  auto policy = make_heuristic("hm");
  for (auto _ : state) {
    policy->reset(model, filled);
    benchmark::DoNotOptimize(policy->decide(model, filled));
  }
}
BENCHMARK(BM_HmColdDecision)->Unit(benchmark::kMillisecond);

// hm on the real YCB scans (more orientations, irregular footprints), when they are present.
void BM_HmDecisionYcb(benchmark::State& state) {
  static std::unique_ptr<catalog::Catalog> ycb;
  static std::unique_ptr<PackingModel> model;
  const std::filesystem::path dir = OPAPACK_YCB_DIR;
  if (!std::filesystem::exists(dir / "index.json")) {
    state.SkipWithError("YCB meshes not found");
    return;
  }
  if (!model) {
    ycb = std::make_unique<catalog::Catalog>(catalog::import_ycb(dir, catalog::default_ycb_properties()));
    model = std::make_unique<PackingModel>(*ycb, ContainerConfig{}, std::vector<std::size_t>{}, 1);
  }
  state.SetLabel("hm, ycb, 32x32x30 cm at 1 cm");
  run_decisions(state, *model, "hm");
}
BENCHMARK(BM_HmDecisionYcb)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Start-up: the whole built-in catalog generated, then its model (orientations and maps at
// 1 cm for every object) built from scratch (arg 0) or read from a warm cache (arg 1), on the
// default worker count (one per core).
void BM_LoadBuiltinWithModel(benchmark::State& state) {
  const bool warm = state.range(0) == 1;
  const auto cache = std::filesystem::temp_directory_path() / ("opapack_bench_cache_" + std::to_string(::getpid()));
  std::filesystem::remove_all(cache);
  if (warm) {
    const auto catalog = catalog::builtin_catalog();
    PackingModel prime(catalog, ContainerConfig{}, {}, 0, cache);
  }
  std::size_t objects = 0;
  for (auto _ : state) {
    const auto catalog = catalog::builtin_catalog();
    PackingModel model(catalog, ContainerConfig{}, {}, 0, warm ? cache : std::filesystem::path());
    objects = model.indices().size();
    benchmark::DoNotOptimize(model);
  }
  std::filesystem::remove_all(cache);
  state.counters["objects"] = static_cast<double>(objects);
  state.SetLabel(warm ? "warm orientation cache" : "no cache");
}
BENCHMARK(BM_LoadBuiltinWithModel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace
}  // namespace opapack::packing

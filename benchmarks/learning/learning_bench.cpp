// OPA-Net's hot paths. Target (issue 6): one full opa decision (observe a buffer of 10, the
// object head, candidates of the chosen object, the placement head over up to 500 of them) in
// at most 2 ms on one core; and the training step (batch 64) that bounds training speed.
// Networks here are freshly initialised: speed does not depend on the weights.
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include "bench_context.hpp"
#include <unistd.h>

#include <filesystem>

#include "model_file.hpp"
#include "opa_net.hpp"
#include "threads.hpp"
#include "opapack/catalog/catalog_io.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/learning/observation.hpp"
#include "opapack/learning/policy.hpp"
#include "opapack/packing/candidates.hpp"
#include "opapack/packing/policy.hpp"

namespace opapack::learning {
namespace {

const catalog::Catalog& builtin() {
  static const catalog::Catalog c = catalog::builtin_catalog();
  return c;
}

const packing::PackingModel& builtin_model() {
  static const packing::PackingModel m(builtin(), packing::ContainerConfig{}, {}, 1);
  return m;
}

const ObjectTable& table() {
  static const ObjectTable t = build_object_table(builtin_model(), NetConfig{}.points);
  return t;
}

packing::PackingState partly_filled(int steps, std::uint64_t seed) {
  const auto& model = builtin_model();
  Rng rng(seed);
  packing::PackingState state(model, packing::make_sequence(model.indices(), 100, rng));
  auto policy = packing::make_heuristic("hm");
  policy->reset(model, state);
  for (int s = 0; s < steps; ++s) {
    const auto d = policy->decide(model, state);
    if (d.status != packing::DecisionStatus::kPlace) break;
    state.apply(model, d.placement);
    state.consume(d.buffer_slot);
  }
  return state;
}

// One decision of the shipped policy class (load_policy on a freshly initialised opa model), on
// a box after 8 placements. `cold` resets the policy first, so every buffered object's offset
// maps are computed from scratch (an episode's first decision, the worst case); warm keeps them,
// as within an episode (there the last placement's cells are folded in, about 0.3 ms more).
// With the clearance summary this includes every buffered object's candidates.
void opa_decision(benchmark::State& state, bool cold) {
  set_compute_threads(1);
  torch::manual_seed(bench::kSeed);
  const auto& model = builtin_model();
  const packing::PackingState filled = partly_filled(8, bench::kSeed);
  const auto model_file = std::filesystem::temp_directory_path() / ("opapack_bench_opa_" + std::to_string(getpid()) + ".pt");
  {
    OpaNet net(NetConfig{}, model.config().nx(), model.config().ny());
    save_model(net, {{"method", "opa"}}, model_file);
  }
  const auto policy = load_policy(model_file, "opa");
  std::filesystem::remove(model_file);
  policy->reset(model, filled);
  packing::Decision decision;
  for (auto _ : state) {
    if (cold) policy->reset(model, filled);
    decision = policy->decide(model, filled);
    benchmark::DoNotOptimize(decision);
  }
  std::vector<packing::Placement> candidates;
  packing::generate_candidates(model, filled, decision.placement.object, candidates);
  state.counters["candidates"] = static_cast<double>(candidates.size());
  state.counters["buffered"] = static_cast<double>(filled.buffer().size());
  state.SetLabel(cold ? "cold offset maps, 1 thread" : "warm offset maps, 1 thread");
}
void BM_OpaDecisionCold(benchmark::State& state) { opa_decision(state, true); }
void BM_OpaDecisionWarm(benchmark::State& state) { opa_decision(state, false); }
BENCHMARK(BM_OpaDecisionCold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpaDecisionWarm)->Unit(benchmark::kMillisecond);

// The network alone at the worst case: 10 objects and 500 candidates.
void BM_OpaForward500(benchmark::State& state) {
  set_compute_threads(1);
  torch::manual_seed(bench::kSeed);
  const auto& model = builtin_model();
  const packing::PackingState filled = partly_filled(8, bench::kSeed);
  OpaNet net(NetConfig{}, model.config().nx(), model.config().ny());
  net->eval();
  Observer observer(model, table());
  BufferObservation observation;
  observer.reset(filled);
  observer.observe(filled, observation);
  CandidateObservation candidates;
  candidates.pose.assign(500 * kPose, 0.1f);
  candidates.place.assign(500 * kPlace, 0.1f);
  for (auto _ : state) {
    c10::InferenceMode guard;
    const auto objects = net->objects(make_object_batch(table(), {&observation}, model.config().nx(), model.config().ny()));
    const auto q = net->placements(objects.tokens[0][0].unsqueeze(0), make_placement_batch({&candidates})).q;
    benchmark::DoNotOptimize(q.data_ptr<float>());
  }
  state.SetLabel("10 objects, 500 candidates, 1 thread");
}
BENCHMARK(BM_OpaForward500)->Unit(benchmark::kMillisecond);

// One training step's network work: forward and backward of both heads on a batch of 64
// (states after 0-30 placements, 300 candidates each) and the two target forwards.
void BM_TrainStep(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  set_compute_threads(threads);
  keep_freed_memory();
  torch::manual_seed(bench::kSeed);
  const auto& model = builtin_model();
  const int nx = model.config().nx(), ny = model.config().ny();
  OpaNet net(NetConfig{}, nx, ny), target(NetConfig{}, nx, ny);
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(6e-5));
  std::vector<BufferObservation> observations(64);
  std::vector<const BufferObservation*> ptrs;
  Observer observer(model, table());
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const auto filled = partly_filled(static_cast<int>(i % 31), bench::kSeed + i % 7);
    observer.reset(filled);
    observer.observe(filled, observations[i]);
    ptrs.push_back(&observations[i]);
  }
  CandidateObservation candidates;
  candidates.pose.assign(300 * kPose, 0.1f);
  candidates.place.assign(300 * kPlace, 0.1f);
  const std::vector<const CandidateObservation*> candidate_ptrs(64, &candidates);
  for (auto _ : state) {
    const auto batch = make_object_batch(table(), ptrs, nx, ny);
    torch::Tensor bootstrap;
    {
      torch::NoGradGuard guard;
      const auto choice = net->objects(batch).q.argmax(1, true);
      bootstrap = target->objects(batch).q.gather(1, choice).squeeze(1);
    }
    const auto objects = net->objects(batch);
    const auto slot = torch::zeros({64}, torch::kLong);
    const auto token = objects.tokens.index({torch::arange(64), slot});
    const auto q = net->placements(token, make_placement_batch(candidate_ptrs)).q.select(1, 0);
    const auto loss = (q - bootstrap).pow(2).mean() + (objects.q.select(1, 0) - bootstrap).pow(2).mean();
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
    benchmark::DoNotOptimize(loss.item<float>());
  }
  state.SetLabel("batch 64, " + std::to_string(threads) + " threads");
}
BENCHMARK(BM_TrainStep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace opapack::learning

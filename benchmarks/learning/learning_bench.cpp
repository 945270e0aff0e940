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
#include "opapack/packing/safety.hpp"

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

// Forwards to a policy and counts its rankings: the search's work per decision.
class CountingPolicy final : public packing::Policy {
 public:
  explicit CountingPolicy(std::unique_ptr<packing::Policy> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  void reset(const packing::PackingModel& m, const packing::PackingState& s) override { inner_->reset(m, s); }
  packing::Decision decide(const packing::PackingModel& m, const packing::PackingState& s) override { return inner_->decide(m, s); }
  void rank(const packing::PackingModel& m, const packing::PackingState& s, std::size_t count, const packing::ChoiceFilter& f,
            std::vector<packing::ScoredChoice>& out) override {
    ++ranks;
    inner_->rank(m, s, count, f, out);
  }
  long ranks = 0;

 private:
  std::unique_ptr<packing::Policy> inner_;
};

// One --safety hard decision of the shipped opa (a freshly initialised one when models/ has
// none) per lookahead depth (the argument; width 3), on a box after 15 hm placements (about half
// of what fits) with a buffer of 10: the search ranks and tries choices on copies of the state, and counts the
// buffered objects that keep a safe place. Target (issue 16): at most 20 ms at the default
// depth on one core.
void BM_HardSafetyDecision(benchmark::State& state) {
  set_compute_threads(1);
  torch::manual_seed(bench::kSeed);
  const auto& model = builtin_model();
  const packing::PackingState filled = partly_filled(15, bench::kSeed);
  const auto shipped = model_path(default_models_dir(), "opa");
  const auto model_file = std::filesystem::exists(shipped)
                              ? shipped
                              : std::filesystem::temp_directory_path() / ("opapack_bench_hard_" + std::to_string(getpid()) + ".pt");
  if (model_file != shipped) {
    OpaNet net(NetConfig{}, model.config().nx(), model.config().ny());
    save_model(net, {{"method", "opa"}}, model_file);
  }
  packing::SafetyOptions options;
  options.lookahead_depth = static_cast<int>(state.range(0));
  auto counting = std::make_unique<CountingPolicy>(load_policy(model_file, "opa"));
  const CountingPolicy* counter = counting.get();
  packing::HardSafetyPolicy policy(std::move(counting), options);
  if (model_file != shipped) std::filesystem::remove(model_file);
  policy.reset(model, filled);
  packing::Decision decision;
  for (auto _ : state) {
    decision = policy.decide(model, filled);
    benchmark::DoNotOptimize(decision);
  }
  state.counters["placed"] = static_cast<double>(filled.placed().size());
  state.counters["buffered"] = static_cast<double>(filled.buffer().size());
  state.counters["ranks"] = static_cast<double>(counter->ranks) / static_cast<double>(state.iterations() + 1);
  state.SetLabel(std::string(model_file == shipped ? "shipped opa" : "untrained opa") + ", depth " +
                 std::to_string(options.lookahead_depth) + ", width 3, 1 thread");
}
BENCHMARK(BM_HardSafetyDecision)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);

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

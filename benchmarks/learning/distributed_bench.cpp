// What a distributed training step adds: the all-reduce of OPA-Net's gradients between two ranks
// on loopback (docs/scale.md), as threads of this program. Each iteration is one averaging of
// the full gradient vector, so its time is the communication cost per learning step.
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include <thread>
#include <vector>

#include "bench_context.hpp"
#include "opa_net.hpp"
#include "opapack/learning/distributed.hpp"

namespace opapack::learning {
namespace {

// A port of its own, away from the default 29500 of a job that may be running beside it.
constexpr std::uint16_t kBenchPort = 29893;

void BM_TwoRankGradientAllReduce(benchmark::State& state) {
  OpaNet net(NetConfig{}, 32, 32);  // the default container's grid
  std::size_t count = 0;
  for (const auto& p : net->parameters()) count += static_cast<std::size_t>(p.numel());
  DistConfig config;
  config.world = 2;
  config.master_port = kBenchPort;
  // Rank 1 sums until rank 0 puts 1 in the slot past the gradients.
  std::thread other([&] {
    DistConfig mine = config;
    mine.rank = 1;
    const auto job = join_job(mine);
    std::vector<float> values(count + 1, 0.5f);
    for (;;) {
      values[count] = 0;
      job->all_reduce_sum(values.data(), values.size());
      if (values[count] > 0) break;
    }
  });
  const auto job = join_job(config);
  std::vector<float> values(count + 1, 0.25f);
  for (auto _ : state) {
    values[count] = 0;
    job->all_reduce_sum(values.data(), values.size());
    benchmark::DoNotOptimize(values.data());
  }
  values[count] = 1;
  job->all_reduce_sum(values.data(), values.size());
  other.join();
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(count * sizeof(float)));
  state.counters["floats"] = static_cast<double>(count);
}
BENCHMARK(BM_TwoRankGradientAllReduce)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace opapack::learning

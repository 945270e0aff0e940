// The main of every benchmark program: the standard runner plus opapack's context (seed, host,
// commit, version) in the report header and in --benchmark_out JSON.
#include <benchmark/benchmark.h>

#include "bench_context.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  opapack::bench::add_context();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

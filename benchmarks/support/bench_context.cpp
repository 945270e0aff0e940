#include "bench_context.hpp"

#include <unistd.h>

#include <string>

#include <benchmark/benchmark.h>

#include "opapack/core/version.hpp"

namespace opapack::bench {

void add_context() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  benchmark::AddCustomContext("opapack_seed", std::to_string(kSeed));
  benchmark::AddCustomContext("opapack_host", host);
  benchmark::AddCustomContext("opapack_commit", git_commit());
  benchmark::AddCustomContext("opapack_version", version());
}

}  // namespace opapack::bench

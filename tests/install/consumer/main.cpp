// Packs one sequence of the built-in catalog with each method named on the command line and
// prints its compactness: the public API, as a project that depends on opapack uses it.
#include <cstdio>
#include <exception>

#include "opapack/catalog/catalog.hpp"
#include "opapack/core/paths.hpp"
#include "opapack/core/version.hpp"
#include "opapack/eval/evaluation.hpp"

int main(int argc, char** argv) {
  try {
    const opapack::catalog::Catalog catalog = opapack::catalog::builtin_catalog();
    opapack::eval::RunConfig run;
    run.subset = "kitchen";
    run.sequence_length = 30;
    run.seed = 7;
    std::printf("opapack %s, models in %s\n", opapack::version(), opapack::models_dir().c_str());
    for (int i = 1; i < argc; ++i) {
      const auto result = opapack::eval::run_pack(catalog, run, argv[i]);
      std::printf("%s: %zu objects packed, compactness %.3f\n", argv[i], result.episode.placements.size(),
                  result.metrics.compactness);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}

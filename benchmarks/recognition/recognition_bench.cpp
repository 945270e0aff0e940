// The offline recogniser: making one (examples and lexicon), and labelling the evaluation set's
// first 200 names. Start-up of the whole CLI (loading its libraries) is not in these figures.
#include <benchmark/benchmark.h>

#include <vector>

#include "opapack/core/csv.hpp"
#include "opapack/core/paths.hpp"
#include "opapack/recognition/recognizer.hpp"
#include "opapack/recognition/wordnet.hpp"

namespace opapack {
namespace {

std::vector<recognition::ObjectDescription> first_names(std::size_t count) {
  const CsvTable table = CsvTable::read_file((data_dir() / "recognition" / "eval_set.csv").string());
  std::vector<recognition::ObjectDescription> out;
  for (const auto& row : table.rows()) {
    if (out.size() == count) break;
    out.emplace_back(row.required("name"), row.number("length_cm"), row.number("width_cm"), row.number("height_cm"));
  }
  return out;
}

// The recogniser as `opapack recognize` makes it: the 42 examples parsed and read in WordNet.
void BM_MakeOfflineRecognizer(benchmark::State& state) {
  if (!recognition::WordNet::available()) {
    state.SkipWithError("WordNet database not installed");
    return;
  }
  for (auto _ : state) {
    const recognition::OfflineRecognizer recognizer(recognition::load_examples(recognition::default_examples()));
    benchmark::DoNotOptimize(&recognizer);
  }
}
BENCHMARK(BM_MakeOfflineRecognizer)->Unit(benchmark::kMillisecond);

// 200 names, once: the cold pass, which reads WordNet's files for every word the examples did
// not (a second pass would hit the per-word cache). The CLI adds loading its libraries.
void BM_Recognize200Names(benchmark::State& state) {
  if (!recognition::WordNet::available()) {
    state.SkipWithError("WordNet database not installed");
    return;
  }
  const auto names = first_names(200);
  const recognition::OfflineRecognizer recognizer(recognition::load_examples(recognition::default_examples()));
  for (auto _ : state) {
    for (const auto& name : names) benchmark::DoNotOptimize(recognizer.recognize(name));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(names.size()));
  state.counters["names"] = static_cast<double>(names.size());
}
BENCHMARK(BM_Recognize200Names)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace opapack

// opapack recognize: properties from names, sizes and optionally meshes and masses; scored
// against the input's labels when asked.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "opapack/catalog/catalog.hpp"
#include "opapack/core/csv.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/named.hpp"
#include "opapack/core/progress.hpp"
#include "opapack/core/version.hpp"
#include "opapack/properties/properties.hpp"
#include "opapack/recognition/labelling.hpp"
#include "opapack/recognition/recognizer.hpp"
#include "opapack/recognition/scoring.hpp"
#include "opapack/recognition/vlm_backend.hpp"

namespace opapack::cli {
namespace {

struct RecognizeOptions {
  std::string in, out, backend = "offline";
  bool explain = false, no_retrieval = false, no_materials_first = false;
  recognition::VlmConfig vlm;
  std::string split;       ///< only rows whose "split" column holds this; empty: every row
  std::string score_json;  ///< where to write the score against the input's labels; empty: none
};

// Prints the score of a labelled run, one property per column as docs/recognition.md shows it.
void print_recognition_score(std::FILE* status, const recognition::RecognitionScore& score) {
  std::fprintf(status, "%zu objects:", score.objects);
  for (std::size_t f = 0; f < properties::kAllFlags.size(); ++f) {
    std::fprintf(status, " %s %.1f%%", std::string(properties::flag_name(properties::kAllFlags[f])).c_str(), 100.0 * score.flags[f].accuracy());
  }
  const double n = static_cast<double>(std::max<std::size_t>(score.objects, 1));
  std::fprintf(status, "; density exact %.1f%%, within one %.1f%%; all fields right %.1f%%\n", 100.0 * static_cast<double>(score.density_exact) / n,
              100.0 * static_cast<double>(score.density_within_one) / n, 100.0 * static_cast<double>(score.all_correct) / n);
}

std::unique_ptr<recognition::Recognizer> make_recognizer(RecognizeOptions& options) {
  auto examples = recognition::load_examples(recognition::default_examples());
  if (options.backend == "vlm") {
    if (options.vlm.cache_dir.empty()) options.vlm.cache_dir = catalog::data_home() / "cache" / "vlm";
    return std::make_unique<recognition::VlmRecognizer>(options.vlm, std::move(examples));
  }
  return std::make_unique<recognition::OfflineRecognizer>(std::move(examples),
                                                          recognition::OfflineOptions{!options.no_retrieval, !options.no_materials_first});
}

int run_recognize(RecognizeOptions options) {
  const auto started = std::chrono::steady_clock::now();
  require_one_of(options.backend, {"offline", "vlm"}, "recogniser backend");
  const bool scoring = !options.score_json.empty();
  check_output(options.out, {options.in});
  if (scoring) check_output(options.score_json, {options.in, options.out});
  const CsvTable table = CsvTable::read_file(options.in);
  table.require_columns(recognition::input_columns());
  if (!options.split.empty()) table.require_columns({"split"});
  if (scoring) table.require_columns(recognition::label_columns());
  const auto recognizer = make_recognizer(options);
  std::vector<recognition::LabelledExample> truth;
  std::vector<recognition::Recognition> answers;
  std::string csv = recognition::labels_csv_header(options.explain);
  std::size_t done = 0;
  // Nothing is written unless every row is labelled: a bad row leaves an earlier output whole.
  ProgressBar progress(table.rows().size(), "recognize", ProgressBar::stderr_is_terminal());
  for (const auto& row : table.rows()) {
    progress.tick();
    if (!options.split.empty() && row.required("split") != options.split) continue;
    const auto input = recognition::read_input_row(row, std::filesystem::path(options.in).parent_path(), scoring);
    const auto answer = recognizer->recognize(input.object);
    if (scoring) {
      truth.push_back({input.object.name, *input.labels});
      answers.push_back(answer);
    }
    csv += recognition::labels_csv_row(input.object.name, answer, options.explain);
    ++done;
  }
  progress.finish();
  write_text_file_atomic(options.out, csv);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::FILE* status = status_stream({&options.out, &options.score_json});
  std::fprintf(status, "labelled %zu objects into %s in %.2f s (%.1f ms per object, start-up included)\n", done, options.out.c_str(), seconds,
              1000.0 * seconds / static_cast<double>(std::max<std::size_t>(done, 1)));
  if (scoring) {
    const auto score = recognition::score_recognitions(truth, answers);
    print_recognition_score(status, score);
    nlohmann::json report = recognition::to_json(score);
    report["input"] = options.in;
    report["split"] = options.split.empty() ? "all" : options.split;
    report["backend"] = options.backend;
    report["retrieval"] = !options.no_retrieval;
    report["materials_first"] = !options.no_materials_first;
    report["commit"] = git_commit();
    report["seconds"] = seconds;
    write_json_file(options.score_json, report);
    std::fprintf(status, "wrote %s\n", options.score_json.c_str());
  }
  return 0;
}

}  // namespace

Command add_recognize_command(CLI::App& app) {
  auto options = std::make_shared<RecognizeOptions>();
  auto* recognize = app.add_subcommand("recognize", "Label objects' properties from their names and sizes");
  recognize->add_option("--in", options->in, "CSV with name,length_cm,width_cm,height_cm")->required();
  recognize->add_option("--out", options->out, "Labels CSV to write")->required();
  recognize->add_option("--backend", options->backend, "offline or vlm")->capture_default_str();
  auto& vlm = options->vlm;
  recognize->add_option("--endpoint", vlm.endpoint, "vlm: OpenAI-compatible base URL, e.g. http://127.0.0.1:8000/v1");
  recognize->add_option("--model", vlm.model, "vlm: model name");
  recognize->add_option("--api-key-env", vlm.api_key_env, "vlm: environment variable with the API key")->capture_default_str();
  recognize->add_option("--timeout-s", vlm.timeout_s, "vlm: seconds per request")->capture_default_str();
  recognize->add_option("--retries", vlm.retries, "vlm: extra attempts on timeouts and HTTP 5xx")->check(whole_number())->capture_default_str();
  recognize->add_flag("--explain", options->explain, "Add each answer's rationale");
  recognize->add_flag("--no-retrieval", options->no_retrieval, "Ablation: ignore the labelled examples");
  recognize->add_flag("--no-materials-first", options->no_materials_first, "Ablation: no fragility and density from the materials");
  recognize->add_option("--split", options->split, "Only rows whose split column holds this value (dev, test, ...)");
  recognize->add_option("--score", options->score_json, "Score the answers against the input's label columns and write the score as JSON");
  return {recognize, [options] { return run_recognize(*options); }};
}

}  // namespace opapack::cli

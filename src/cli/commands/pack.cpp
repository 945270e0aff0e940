// opapack pack: one sequence, one method, the placements and views of the packed box.
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/eval/evaluation.hpp"
#include "opapack/viz/gltf.hpp"
#include "opapack/viz/render.hpp"
#include "opapack/viz/viewer.hpp"

namespace opapack::cli {
namespace {

struct PackOptions {
  eval::RunConfig run;
  std::string method = "hm";
  std::string json, html, gltf, png;  ///< outputs; empty: not written
};

std::string kg_or_na(double kg) { return std::isnan(kg) ? "n/a" : fmt::format("{:.2f}", kg); }

int run_pack(const CommonOptions& common, PackOptions options) {
  auto& run = options.run;
  apply_common(common, run);
  for (const auto* file : {&options.json, &options.html, &options.gltf, &options.png}) check_output(*file, inputs_of(common, run));
  if (!options.html.empty() && !viz::viewer_available()) {
    throw_usage("--html: this opapack was built with -DOPAPACK_BUILD_VIEWER=OFF and has no viewer page; write --gltf or --png instead");
  }
  const auto cat = load_catalog(common);
  const auto result = eval::run_pack(cat, run, options.method);
  if (!options.json.empty()) write_json_file(options.json, eval::pack_json(cat, result));
  const auto scene = viz::packed_scene(*result.model, result.boxes, run.metrics);  // boxes side by side
  if (!options.html.empty()) {
    const std::string title = options.method + " on " + run.subset + ", seed " + std::to_string(run.seed) + " (" +
                              (run.physics == "none" ? std::string("no physics") : run.physics) + ")";
    viz::write_viewer_html(viz::viewer_scene(scene, eval::metrics_json(result.metrics), options.method, title), options.html);
  }
  if (!options.gltf.empty()) viz::write_glb(scene, options.method, eval::metrics_json(result.metrics), options.gltf);
  if (!options.png.empty()) viz::write_png(scene, options.png);
  const auto& m = result.metrics;
  std::FILE* status = status_stream({&options.json, &options.html, &options.gltf, &options.png});
  std::fprintf(status, "%s on %s (seed %llu): packed %d of %d, compactness %.3f, avoidance %s (%d close pairs), "
              "pressure on fragile %s kg, %.3f ms per decision\n",
              options.method.c_str(), run.subset.c_str(), static_cast<unsigned long long>(run.seed), m.objects_packed,
              m.sequence_length, m.compactness, m.avoidance_ok ? "ok" : "violated", m.close_avoidance_pairs,
              kg_or_na(m.pressure_fragile_kg).c_str(), m.decision_ms);
  if (run.physics != "none") {
    std::fprintf(status, "physics %s: %d fell out, %d moved more than 2 cm, contact pressure on fragile %s kg\n", run.physics.c_str(),
                m.fallen, m.moved, kg_or_na(m.pressure_fragile_contact_kg).c_str());
  }
  if (run.several_boxes()) {
    std::fprintf(status, "%d boxes used, compactness of the closed boxes %s\n", m.boxes_used,
                std::isnan(m.compactness_closed) ? "n/a (one box)" : fmt::format("{:.3f}", m.compactness_closed).c_str());
  }
  if (run.safety == "hard") {
    std::string ids;
    for (const auto& id : m.set_aside_ids) ids += (ids.empty() ? "" : ", ") + id;
    std::fprintf(status, "hard safety: %zu set aside%s\n", m.set_aside_ids.size(), ids.empty() ? "" : (" (" + ids + ")").c_str());
  }
  for (const auto* file : {&options.json, &options.html, &options.gltf, &options.png}) {
    if (!file->empty()) std::fprintf(status, "wrote %s\n", file->c_str());
  }
  return 0;
}

}  // namespace

Command add_pack_command(CLI::App& app, CommonOptions& common) {
  auto options = std::make_shared<PackOptions>();
  auto* pack = app.add_subcommand("pack", "Pack one sequence with one method and write the placements");
  add_run_options(*pack, common, options->run);
  pack->add_option("--method", options->method, "A heuristic (firstfit, dbl, minz, hm), a learned method (irbpp, opa, ...) or name=model.pt")
      ->capture_default_str();
  pack->add_option("--out", options->json, "Result JSON file");
  pack->add_option("--html", options->html, "Viewer page: one self-contained HTML file (docs/viewer.md)");
  pack->add_option("--gltf", options->gltf, "The packed scene as binary glTF (.glb), names and properties in extras");
  pack->add_option("--png", options->png, "An offscreen rendering of the packed scene (PNG, 1200 x 900)");
  return {pack, [&common, options] { return run_pack(common, *options); }};
}

}  // namespace opapack::cli

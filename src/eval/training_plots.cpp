#include "opapack/eval/training_plots.hpp"

#include "opapack/learning/training_log.hpp"
#include "opapack/viz/svg_plot.hpp"

namespace opapack::eval {

std::string training_curves_svg(const std::vector<std::pair<std::string, std::filesystem::path>>& runs, const std::string& title) {
  std::vector<viz::TrainingRun> curves;
  for (const auto& [label, folder] : runs) {
    const learning::TrainingCurves read = learning::read_training_curves(folder);
    viz::TrainingRun run;
    run.label = label;
    run.logs_fragile_loads = read.logs_fragile_loads;
    for (const auto& row : read.rows) {
      run.env_steps.push_back(static_cast<double>(row.env_steps));
      run.episode_return.push_back(row.episode_return);
      run.compactness.push_back(row.compactness);
      run.avoidance_ok.push_back(row.avoidance_ok);
      run.fragile_loaded.push_back(row.fragile_loaded);
    }
    curves.push_back(std::move(run));
  }
  return viz::svg_panels(viz::training_panels(curves), 2, title);
}

}  // namespace opapack::eval

#include "opapack/learning/policy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>

#include <fmt/format.h>

#include "model_file.hpp"
#include "threads.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/paths.hpp"

namespace opapack::learning {
namespace {

class LearnedPolicy final : public packing::Policy {
 public:
  LearnedPolicy(LoadedModel model, std::filesystem::path file, std::string name, double close_distance_m)
      : net_(std::move(model.net)),
        file_(std::move(file)),
        trained_container_(model.metadata.container),
        name_(std::move(name)),
        close_distance_m_(feature_close_distance(model.metadata.close_distance_m, close_distance_m)) {}
  std::string name() const override { return name_; }

  void reset(const packing::PackingModel& model, const packing::PackingState& state) override {
    if (model_ != &model) {
      check_grid(model.config());
      table_ = build_object_table(model, net_->config().points);
      ObserverOptions options;
      options.clearance_summary = net_->config().map_encoders;
      options.close_distance_m = close_distance_m_;
      observer_ = std::make_unique<Observer>(model, table_, options);
      model_ = &model;
    }
    observer_->reset(state);
  }

  packing::Decision decide(const packing::PackingModel& model, const packing::PackingState& state) override {
    return packing::first_ranked(*this, model, state, decided_);
  }

  // The policy's choice is two-stage: the object with the highest object Q among those with a
  // candidate, then its candidate with the highest placement Q (ties: the first). A choice's
  // score is its object's Q plus the placement's advantage over that object's best placement,
  // so each object's best choice scores its object Q and the ranking's first is that choice.
  // As no choice of an object scores above its object Q, objects are visited best first and
  // the search stops at the first object that cannot enter the ranking; a ranking of one
  // evaluates the candidates of the chosen object only.
  void rank(const packing::PackingModel& model, const packing::PackingState& state, std::size_t count,
            const packing::ChoiceFilter& admissible, std::vector<packing::ScoredChoice>& out) override {
    out.clear();
    if (count == 0) return;
    observer_->observe(state, observation_);
    if (!observation_.any_fits()) return;
    c10::InferenceMode guard;
    const int nx = model.config().nx(), ny = model.config().ny();
    const ObjectOutput objects = net_->objects(make_object_batch(table_, {&observation_}, nx, ny));
    const torch::Tensor q = objects.q[0].contiguous();
    const float* object_q = q.data_ptr<float>();
    slot_order_.clear();
    for (std::size_t slot = 0; slot < observation_.count; ++slot) {
      if (object_q[slot] > kMaskedQ * 0.5f) slot_order_.push_back(slot);
    }
    std::stable_sort(slot_order_.begin(), slot_order_.end(), [&](std::size_t a, std::size_t b) { return object_q[a] > object_q[b]; });
    const auto full_and_above = [&](double score) { return out.size() == count && score <= out.back().score; };
    for (const std::size_t slot : slot_order_) {
      if (full_and_above(object_q[slot])) break;
      observer_->observe_candidates(state, observation_, slot, candidates_);
      if (candidates_.size() == 0) continue;
      const torch::Tensor placement_q =
          net_->placements(objects.tokens[0][static_cast<std::int64_t>(slot)].unsqueeze(0), make_placement_batch({&candidates_})).q[0].contiguous();
      const float* pq = placement_q.data_ptr<float>();
      const int best = argmax_valid(pq, candidates_.size());
      if (best < 0) continue;
      const auto offer = [&](std::size_t i) {
        const double score = static_cast<double>(object_q[slot]) + static_cast<double>(pq[i]) - static_cast<double>(pq[best]);
        if (full_and_above(score)) return false;  // nor can any later candidate of this object
        if (!admissible(slot, candidates_.placements[i])) return true;
        if (out.size() == count) out.pop_back();
        const auto at = std::upper_bound(out.begin(), out.end(), score,
                                         [](double value, const packing::ScoredChoice& c) { return value > c.score; });
        out.insert(at, packing::ScoredChoice{slot, candidates_.placements[i], score});
        return true;
      };
      // The best candidate first: when the ranking is then full down to its score (a ranking of
      // one, as decide() asks for), the others need not be sorted.
      if (!offer(static_cast<std::size_t>(best)) || full_and_above(object_q[slot])) continue;
      candidate_order_.clear();
      for (std::size_t i = 0; i < candidates_.size(); ++i) {
        if (i != static_cast<std::size_t>(best) && pq[i] > kMaskedQ * 0.5f) candidate_order_.push_back(i);
      }
      std::stable_sort(candidate_order_.begin(), candidate_order_.end(), [&](std::size_t a, std::size_t b) { return pq[a] > pq[b]; });
      for (const std::size_t i : candidate_order_) {
        if (!offer(i)) break;
      }
    }
  }

 private:
  // The network's maps are of the grid it was trained on; another grid is the user's choice to
  // fix (a model for that container), not an internal error deep in a forward pass.
  void check_grid(const packing::ContainerConfig& c) const {
    if (c.nx() == net_->nx() && c.ny() == net_->ny()) return;
    std::string trained;
    if (trained_container_) {
      const auto& t = *trained_container_;
      trained = fmt::format(" ({:.1f} x {:.1f} cm at {:.1f} cm cells)", 100 * t.width_m, 100 * t.length_m, 100 * t.cell_m);
    }
    throw_usage(fmt::format("method '{}': model {} was trained on a {} x {} cell grid{}; this run's container is {} x {} cells "
                            "({:.1f} x {:.1f} cm at {:.1f} cm): train a model for it (opapack train --container-cm ... --cell-cm ...)",
                            name_, file_.string(), net_->nx(), net_->ny(), trained, c.nx(), c.ny(), 100 * c.width_m, 100 * c.length_m,
                            100 * c.cell_m));
  }

  OpaNet net_;
  std::filesystem::path file_;
  std::optional<packing::ContainerConfig> trained_container_;  ///< the container the model was trained with, when recorded
  std::string name_;
  double close_distance_m_;
  const packing::PackingModel* model_ = nullptr;
  ObjectTable table_;
  std::unique_ptr<Observer> observer_;
  BufferObservation observation_;
  CandidateObservation candidates_;
  std::vector<std::size_t> slot_order_, candidate_order_;
  std::vector<packing::ScoredChoice> decided_;
};

}  // namespace

std::filesystem::path default_models_dir() {
  return opapack::models_dir();
}

std::filesystem::path model_path(const std::filesystem::path& models_dir, const std::string& method) {
  return models_dir / method / "model.pt";
}

double feature_close_distance(std::optional<double> trained_close_distance_m, double run_close_distance_m) {
  // A model trained with a d_close above the metric's has learned to keep that wider gap (so
  // that it survives settling); its features must keep showing it that wider band. Models
  // written before d_close was recorded have none and take the run's.
  return std::max(run_close_distance_m, trained_close_distance_m.value_or(run_close_distance_m));
}

nlohmann::json read_model_metadata(const std::filesystem::path& model_file) { return load_model(model_file).metadata.json; }

std::unique_ptr<packing::Policy> load_policy(const std::filesystem::path& model_file, const std::string& name,
                                             double close_distance_m, const std::string& trained_as) {
  if (!std::isfinite(close_distance_m) || close_distance_m <= 0) {
    throw_usage("policy " + name + ": close distance " + std::to_string(close_distance_m) + " m must be positive");
  }
  set_compute_threads(1);
  keep_freed_memory();
  LoadedModel model = load_model(model_file);
  if (!trained_as.empty()) {
    if (model.metadata.method != trained_as) {
      throw_input(model_file.string(), "holds a model of method " + (model.metadata.method.empty() ? std::string("(none)") : "'" + model.metadata.method + "'") +
                                           ", not '" + trained_as + "'; load it under its own name, or under any name as " + name +
                                           "=" + model_file.string());
    }
  }
  return std::make_unique<LearnedPolicy>(std::move(model), model_file, name, close_distance_m);
}

}  // namespace opapack::learning

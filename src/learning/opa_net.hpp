#pragma once
// OPA-Net in LibTorch. Internal to the learning module: the only place with torch headers.
//
// Shapes (B batch, K buffer slots, P points, N candidates, H hidden, nx x ny grid):
//   objects():    maps [B, kMaps, nx, ny], points [B, K, P, 3], props [B, K, kProps],
//                 partners [B, K, kPartnerFlagCount], summary [B, K, kSummary], fits [B, K] bool
//                 -> q [B, K] (slots that do not fit hold kMaskedQ), tokens [B, K, H]
//   placements(): token [B, H], pose [B, N, kPose], place [B, N, kPlace], mask [B, N] bool
//                 -> q [B, N] (masked candidates hold kMaskedQ)
// Each output also carries the dueling value V [B].
// Both heads are dueling: Q = V + A - mean(A), the mean over the valid entries only.

#include <torch/torch.h>

#include <vector>

#include "opapack/learning/config.hpp"
#include "opapack/learning/observation.hpp"

namespace opapack::learning {

inline constexpr float kMaskedQ = -1e9f;

struct ObjectBatch {
  torch::Tensor maps, points, props, partners, summary, fits;
};

struct ObjectOutput {
  torch::Tensor q, tokens, value;  ///< value [B]: the dueling V
};

struct PlacementOutput {
  torch::Tensor q, value;  ///< q [B, N], value [B]
};

struct PlacementBatch {
  torch::Tensor pose, place, mask;
};

class OpaNetImpl : public torch::nn::Module {
 public:
  /// @throws Error(kUsage) for a grid smaller than 4 x 4.
  OpaNetImpl(const NetConfig& config, int nx, int ny);
  ObjectOutput objects(const ObjectBatch& batch);
  PlacementOutput placements(const torch::Tensor& token, const PlacementBatch& batch);
  const NetConfig& config() const { return config_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }

 private:
  torch::Tensor encode_maps(const ObjectBatch& batch);
  NetConfig config_;
  int nx_, ny_;
  torch::nn::Sequential point_mlp{nullptr}, property_mlp{nullptr}, summary_mlp{nullptr}, map_cnn{nullptr}, avoid_cnn{nullptr},
      object_mlp{nullptr}, object_advantage{nullptr}, object_value{nullptr}, token_projection{nullptr}, pose_mlp{nullptr},
      place_mlp{nullptr}, candidate_mlp{nullptr}, placement_advantage{nullptr}, placement_value{nullptr};
};
TORCH_MODULE(OpaNet);

/// Copies `source`, a network with a subset of `target`'s parts (the property embedding, the
/// map encoders), into `target` so that `target` computes the same Q-values until it learns:
/// the weights that read inputs the source does not have (H_G, the property embedding, the
/// avoidance CNN, the property features of summaries and candidates) are zero; the parts the
/// source lacks keep their initial weights, which those zeros silence.
/// @throws Error(kUsage) naming both configurations when the source has a part the target lacks,
/// or differs in hidden width, points or grid.
void init_from(OpaNetImpl& target, OpaNetImpl& source);

/// Stacks observations into an object batch; points, props and partners come from `table`.
ObjectBatch make_object_batch(const ObjectTable& table, const std::vector<const BufferObservation*>& observations, int nx,
                              int ny);
/// Pads candidate observations to the largest n of the batch.
PlacementBatch make_placement_batch(const std::vector<const CandidateObservation*>& candidates);

/// Greedy choice among the entries of a q row that are not masked; -1 when all are.
int argmax_valid(const float* q, std::size_t n);

}  // namespace opapack::learning

#include "opa_net.hpp"

#include <algorithm>
#include <string>

#include "opapack/core/error.hpp"

namespace opapack::learning {
namespace {

namespace nn = torch::nn;

constexpr int kShape = 64, kProperty = 16, kSummaryWidth = 32, kMapWidth = 64, kAvoidWidth = 32, kPoseWidth = 32,
              kPlaceWidth = 64, kHead = 64;

nn::Sequential mlp(std::initializer_list<int> widths, bool relu_last = true) {
  nn::Sequential s;
  const std::vector<int> w(widths);
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    s->push_back(nn::Linear(w[i], w[i + 1]));
    if (relu_last || i + 2 < w.size()) s->push_back(nn::ReLU());
  }
  return s;
}

int place_columns(const NetConfig& c) { return c.map_encoders ? kPlace : kGeometricPlace; }
int summary_columns(const NetConfig& c) { return c.map_encoders ? kSummary : kGeometricSummary; }

/// Column offsets of the token parts in object_mlp's input, in the order objects() concatenates
/// them, and the input's width.
struct TokenLayout {
  int shape, property, summary, maps, avoid;  // -1: the part is off
  int width;
};
TokenLayout token_layout(const NetConfig& c) {
  TokenLayout l{};
  int at = 0;
  l.shape = at, at += kShape;
  l.property = c.property_embedding ? at : -1, at += c.property_embedding ? kProperty : 0;
  l.summary = at, at += kSummaryWidth;
  l.maps = at, at += kMapWidth;
  l.avoid = c.map_encoders ? at : -1, at += c.map_encoders ? kAvoidWidth : 0;
  l.width = at;
  return l;
}

/// Mean over the valid entries of dimension 1: x [B, M, C], mask [B, M] -> [B, C].
torch::Tensor masked_mean(const torch::Tensor& x, const torch::Tensor& mask) {
  const auto m = mask.to(x.dtype()).unsqueeze(-1);
  return (x * m).sum(1) / m.sum(1).clamp_min(1.0);
}

/// Dueling combination: value [B, 1], advantage [B, M], mask [B, M] -> q [B, M].
torch::Tensor duel(const torch::Tensor& value, const torch::Tensor& advantage, const torch::Tensor& mask) {
  const auto m = mask.to(advantage.dtype());
  const auto mean = (advantage * m).sum(1, true) / m.sum(1, true).clamp_min(1.0);
  return (value + advantage - mean).masked_fill(mask.logical_not(), kMaskedQ);
}

}  // namespace

OpaNetImpl::OpaNetImpl(const NetConfig& config, int nx, int ny) : config_(config), nx_(nx), ny_(ny) {
  if (nx < 4 || ny < 4) throw_usage("OPA-Net needs a grid of at least 4 x 4 cells, got " + std::to_string(nx) + " x " + std::to_string(ny));
  const int h = config.hidden;
  point_mlp = register_module("point_mlp", mlp({3, 32, kShape}));
  if (config.property_embedding) property_mlp = register_module("property_mlp", mlp({kProps, kProperty, kProperty}));
  summary_mlp = register_module("summary_mlp", mlp({summary_columns(config), kSummaryWidth}));
  // H_C (and H_G) once per state; H_D^b, which differs per buffered object, by a lighter CNN per slot.
  const int shared_channels = config.map_encoders ? 2 : 1;
  map_cnn = register_module(
      "map_cnn",
      nn::Sequential(nn::Conv2d(nn::Conv2dOptions(shared_channels, 8, 3).stride(2).padding(1)), nn::ReLU(),
                     nn::Conv2d(nn::Conv2dOptions(8, 16, 3).stride(2).padding(1)), nn::ReLU(),
                     nn::Conv2d(nn::Conv2dOptions(16, 16, 3).stride(2).padding(1)), nn::ReLU(),
                     nn::AdaptiveAvgPool2d(nn::AdaptiveAvgPool2dOptions({4, 4})), nn::Flatten(), nn::Linear(16 * 16, kMapWidth),
                     nn::ReLU()));
  if (config.map_encoders) {
    avoid_cnn = register_module(
        "avoid_cnn",
        nn::Sequential(nn::Conv2d(nn::Conv2dOptions(1, 4, 3).stride(2).padding(1)), nn::ReLU(),
                       nn::Conv2d(nn::Conv2dOptions(4, 8, 3).stride(2).padding(1)), nn::ReLU(),
                       nn::Conv2d(nn::Conv2dOptions(8, 8, 3).stride(2).padding(1)), nn::ReLU(),
                       nn::AdaptiveAvgPool2d(nn::AdaptiveAvgPool2dOptions({4, 4})), nn::Flatten(), nn::Linear(8 * 16, kAvoidWidth),
                       nn::ReLU()));
  }
  object_mlp = register_module("object_mlp", mlp({token_layout(config).width, h, h}));
  object_advantage = register_module("object_advantage", mlp({h, kHead, 1}, false));
  object_value = register_module("object_value", mlp({h, kHead, 1}, false));
  token_projection = register_module("token_projection", mlp({h, kHead}));
  pose_mlp = register_module("pose_mlp", mlp({kPose, kPoseWidth}));
  place_mlp = register_module("place_mlp", mlp({place_columns(config), kPlaceWidth, kPlaceWidth}));
  candidate_mlp = register_module("candidate_mlp", mlp({kHead + kPoseWidth + kPlaceWidth, h, kHead}));
  placement_advantage = register_module("placement_advantage", mlp({kHead, 1}, false));
  placement_value = register_module("placement_value", mlp({2 * kHead, kHead, 1}, false));
}

torch::Tensor OpaNetImpl::encode_maps(const ObjectBatch& batch) {
  const auto b = batch.maps.size(0);
  const auto k = batch.fits.size(1);
  const auto shared = map_cnn->forward(batch.maps.slice(1, 0, config_.map_encoders ? 2 : 1)).unsqueeze(1).expand({b, k, kMapWidth});
  if (!config_.map_encoders) return shared;
  // H_D^b per slot: the highest partner map among the classes slot b must avoid.
  const auto partner_maps = batch.maps.slice(1, 2, kMaps);  // [B, F, nx, ny]
  const auto avoid = (partner_maps.unsqueeze(1) * batch.partners.unsqueeze(-1).unsqueeze(-1)).amax(2);  // [B, K, nx, ny]
  const auto per_slot = avoid_cnn->forward(avoid.reshape({b * k, 1, nx_, ny_})).reshape({b, k, kAvoidWidth});
  return torch::cat({shared, per_slot}, 2);
}

ObjectOutput OpaNetImpl::objects(const ObjectBatch& batch) {
  const auto b = batch.points.size(0), k = batch.points.size(1), p = batch.points.size(2);
  TORCH_CHECK(batch.maps.dim() == 4 && batch.maps.size(1) == kMaps && batch.maps.size(2) == nx_ && batch.maps.size(3) == ny_,
              "maps must be [B, ", kMaps, ", ", nx_, ", ", ny_, "], got ", batch.maps.sizes());
  TORCH_CHECK(batch.points.dim() == 4 && batch.points.size(3) == 3, "points must be [B, K, P, 3], got ", batch.points.sizes());
  TORCH_CHECK(batch.summary.sizes() == torch::IntArrayRef({b, k, kSummary}), "summary must be [B, K, ", kSummary, "], got ",
              batch.summary.sizes());
  TORCH_CHECK(batch.fits.sizes() == torch::IntArrayRef({b, k}), "fits must be [B, K], got ", batch.fits.sizes());
  std::vector<torch::Tensor> parts;
  parts.push_back(std::get<0>(point_mlp->forward(batch.points.reshape({b * k * p, 3})).reshape({b, k, p, kShape}).max(2)));
  if (config_.property_embedding) parts.push_back(property_mlp->forward(batch.props));
  parts.push_back(summary_mlp->forward(batch.summary.slice(2, 0, summary_columns(config_))));
  parts.push_back(encode_maps(batch));
  const auto tokens = object_mlp->forward(torch::cat(parts, 2));  // [B, K, H]
  const auto advantage = object_advantage->forward(tokens).squeeze(-1);
  const auto value = object_value->forward(masked_mean(tokens, batch.fits));
  return {duel(value, advantage, batch.fits), tokens, value.squeeze(1)};
}

PlacementOutput OpaNetImpl::placements(const torch::Tensor& token, const PlacementBatch& batch) {
  const auto b = batch.pose.size(0), n = batch.pose.size(1);
  TORCH_CHECK(token.dim() == 2 && token.size(0) == b, "token must be [B, H], got ", token.sizes());
  TORCH_CHECK(batch.pose.dim() == 3 && batch.pose.size(2) == kPose, "pose must be [B, N, ", kPose, "], got ", batch.pose.sizes());
  TORCH_CHECK(batch.place.sizes() == torch::IntArrayRef({b, n, kPlace}), "place must be [B, N, ", kPlace, "], got ",
              batch.place.sizes());
  TORCH_CHECK(batch.mask.sizes() == torch::IntArrayRef({b, n}), "mask must be [B, N], got ", batch.mask.sizes());
  const auto projected = token_projection->forward(token);  // [B, 64]
  const auto place = place_mlp->forward(batch.place.slice(2, 0, place_columns(config_)));
  const auto hidden =
      candidate_mlp->forward(torch::cat({projected.unsqueeze(1).expand({b, n, kHead}), pose_mlp->forward(batch.pose), place}, 2));
  const auto advantage = placement_advantage->forward(hidden).squeeze(-1);
  const auto value = placement_value->forward(torch::cat({projected, masked_mean(hidden, batch.mask)}, 1));
  return {duel(value, advantage, batch.mask), value.squeeze(1)};
}

namespace {

std::string describe(const OpaNetImpl& net) {
  const NetConfig& c = net.config();
  return std::string("property embedding ") + (c.property_embedding ? "on" : "off") + ", map encoders " +
         (c.map_encoders ? "on" : "off") + ", hidden " + std::to_string(c.hidden) + ", points " + std::to_string(c.points) +
         ", grid " + std::to_string(net.nx()) + " x " + std::to_string(net.ny());
}

}  // namespace

void init_from(OpaNetImpl& target, OpaNetImpl& source) {
  const NetConfig &to = target.config(), &from = source.config();
  if ((from.property_embedding && !to.property_embedding) || (from.map_encoders && !to.map_encoders) || from.hidden != to.hidden ||
      from.points != to.points || source.nx() != target.nx() || source.ny() != target.ny()) {
    throw_usage("cannot start a network with " + describe(target) + " from one with " + describe(source));
  }
  torch::NoGradGuard guard;
  const auto from_params = source.named_parameters();
  const TokenLayout a = token_layout(from), b = token_layout(to);
  for (auto& item : target.named_parameters()) {
    torch::Tensor& t = item.value();
    const torch::Tensor* s = from_params.find(item.key());
    if (s == nullptr) continue;  // a part the source lacks: silenced below by zero input weights
    if (s->sizes() == t.sizes()) {
      t.copy_(*s);
    } else if (item.key() == "object_mlp.0.weight") {
      t.zero_();
      const auto block = [&](int from_at, int to_at, int width) {
        if (from_at >= 0 && to_at >= 0) t.slice(1, to_at, to_at + width).copy_(s->slice(1, from_at, from_at + width));
      };
      block(a.shape, b.shape, kShape);
      block(a.property, b.property, kProperty);
      block(a.summary, b.summary, kSummaryWidth);
      block(a.maps, b.maps, kMapWidth);
      block(a.avoid, b.avoid, kAvoidWidth);
    } else if (s->dim() == t.dim() && s->size(0) == t.size(0) && s->size(1) < t.size(1)) {
      // summary_mlp, place_mlp and map_cnn read the geometric columns (channel H_C) first.
      t.zero_();
      t.slice(1, 0, s->size(1)).copy_(*s);
    } else {
      throw_internal("init_from: parameter " + item.key() + " has no rule for its shape change");
    }
  }
}

ObjectBatch make_object_batch(const ObjectTable& table, const std::vector<const BufferObservation*>& observations, int nx,
                              int ny) {
  const auto b = static_cast<std::int64_t>(observations.size());
  std::int64_t k = 0;
  for (const auto* o : observations) k = std::max<std::int64_t>(k, static_cast<std::int64_t>(o->slots));
  const std::int64_t cells = static_cast<std::int64_t>(nx) * ny, p = table.points;
  ObjectBatch out;
  out.maps = torch::empty({b, kMaps, nx, ny});
  out.points = torch::zeros({b, k, p, 3});
  out.props = torch::zeros({b, k, kProps});
  out.partners = torch::zeros({b, k, kPartnerFlagCount});
  out.summary = torch::zeros({b, k, kSummary});
  out.fits = torch::zeros({b, k}, torch::kBool);
  float* maps = out.maps.data_ptr<float>();
  float* points = out.points.data_ptr<float>();
  float* props = out.props.data_ptr<float>();
  float* partners = out.partners.data_ptr<float>();
  float* summary = out.summary.data_ptr<float>();
  bool* fits = out.fits.data_ptr<bool>();
  for (std::int64_t i = 0; i < b; ++i) {
    const BufferObservation& o = *observations[static_cast<std::size_t>(i)];
    if (o.maps.size() != static_cast<std::size_t>(kMaps * cells)) throw_internal("observation maps do not match the grid");
    std::copy(o.maps.begin(), o.maps.end(), maps + i * kMaps * cells);
    std::copy(o.summary.begin(), o.summary.end(), summary + i * k * kSummary);
    for (std::size_t s = 0; s < o.slots; ++s) {
      const auto slot = static_cast<std::int64_t>(s);
      fits[i * k + slot] = o.fits[s] != 0;
      const int row = o.object_rows[s];
      if (row < 0) continue;
      const auto r = static_cast<std::size_t>(row);
      std::copy_n(table.surface_points.begin() + static_cast<std::ptrdiff_t>(r * static_cast<std::size_t>(p) * 3), p * 3,
                  points + (i * k + slot) * p * 3);
      std::copy_n(table.props.begin() + static_cast<std::ptrdiff_t>(r * kProps), kProps, props + (i * k + slot) * kProps);
      std::copy_n(table.partners.begin() + static_cast<std::ptrdiff_t>(r * kPartnerFlagCount), kPartnerFlagCount,
                  partners + (i * k + slot) * kPartnerFlagCount);
    }
  }
  return out;
}

PlacementBatch make_placement_batch(const std::vector<const CandidateObservation*>& candidates) {
  const auto b = static_cast<std::int64_t>(candidates.size());
  std::int64_t n = 1;
  for (const auto* c : candidates) n = std::max<std::int64_t>(n, static_cast<std::int64_t>(c->size()));
  PlacementBatch out;
  out.pose = torch::zeros({b, n, kPose});
  out.place = torch::zeros({b, n, kPlace});
  out.mask = torch::zeros({b, n}, torch::kBool);
  float* pose = out.pose.data_ptr<float>();
  float* place = out.place.data_ptr<float>();
  bool* mask = out.mask.data_ptr<bool>();
  for (std::int64_t i = 0; i < b; ++i) {
    const CandidateObservation& c = *candidates[static_cast<std::size_t>(i)];
    std::copy(c.pose.begin(), c.pose.end(), pose + i * n * kPose);
    std::copy(c.place.begin(), c.place.end(), place + i * n * kPlace);
    std::fill_n(mask + i * n, c.size(), true);
  }
  return out;
}

int argmax_valid(const float* q, std::size_t n) {
  int best = -1;
  for (std::size_t i = 0; i < n; ++i) {
    if (q[i] <= kMaskedQ * 0.5f) continue;
    if (best < 0 || q[i] > q[static_cast<std::size_t>(best)]) best = static_cast<int>(i);
  }
  return best;
}

}  // namespace opapack::learning

#include "nodes/stages/learning/map_losses.h"

namespace furrow {

namespace {
// Sum over each map of `per_texel`, divided by its count of valid texels, then the batch mean.
torch::Tensor mean_over_valid(const torch::Tensor& per_texel, const torch::Tensor& mask) {
  const auto sums = (per_texel * mask).sum({1, 2, 3});
  const auto counts = mask.sum({1, 2, 3}).clamp_min(1);
  return (sums / counts).mean();
}
}  // namespace

torch::Tensor edge_weight(const torch::Tensor& truth, const torch::Tensor& mask, double alpha) {
  using torch::indexing::Slice;
  const auto W = truth.size(3), H = truth.size(2);
  auto gx = torch::zeros_like(truth), gy = torch::zeros_like(truth);
  // Forward differences, counted only where both texels are valid.
  const auto dx = (truth.index({Slice(), Slice(), Slice(), Slice(1, W)}) - truth.index({Slice(), Slice(), Slice(), Slice(0, W - 1)})).abs() *
                  mask.index({Slice(), Slice(), Slice(), Slice(1, W)}) * mask.index({Slice(), Slice(), Slice(), Slice(0, W - 1)});
  const auto dy = (truth.index({Slice(), Slice(), Slice(1, H), Slice()}) - truth.index({Slice(), Slice(), Slice(0, H - 1), Slice()})).abs() *
                  mask.index({Slice(), Slice(), Slice(1, H), Slice()}) * mask.index({Slice(), Slice(), Slice(0, H - 1), Slice()});
  gx.index_put_({Slice(), Slice(), Slice(), Slice(0, W - 1)}, dx);
  gy.index_put_({Slice(), Slice(), Slice(0, H - 1), Slice()}, dy);
  return torch::log(alpha * torch::maximum(gx, gy) + 1) * mask;
}

torch::Tensor masked_l1(const torch::Tensor& prediction, const torch::Tensor& truth, const torch::Tensor& mask) {
  return mean_over_valid((prediction - truth).abs(), mask);
}

torch::Tensor weighted_l1(const torch::Tensor& prediction, const torch::Tensor& truth, const torch::Tensor& mask,
                          const torch::Tensor& weight) {
  return mean_over_valid(weight * (prediction - truth).abs(), mask);
}

torch::Tensor kl_divergence(const torch::Tensor& mu, const torch::Tensor& logvar) {
  return (0.5 * (logvar.exp() + mu.pow(2) - logvar - 1)).sum(1).mean();
}

}  // namespace furrow

#pragma once
// The VAE's loss terms (paper Eq. 5, 7, 8, 9) on masked maps. Internal to the
// learning library (libtorch).
//
// Units, as the equations have them: a map term is a mean over the valid
// texels of a map (Eq. 7's 1/N), KL is a sum over the latent dimensions
// (Eq. 5); both are averaged over the batch. Maps are in the network's units
// (displacement / map scale, within tanh's range).
#include <torch/torch.h>

namespace furrow {

// Eq. 8's weight log(alpha·G + 1), G = max(|∂x|, |∂y|) of the ground truth by
// forward differences, taken only where both texels are valid (0 elsewhere).
// `truth` and `mask` are N×1×H×W. train_vae passes the truth divided by the
// map range (largest |value| → 1, linear, whatever the network's encoding), so
// alpha means what it means for the paper's maps in tanh's range.
torch::Tensor edge_weight(const torch::Tensor& truth, const torch::Tensor& mask, double alpha);

// Eq. 7: mean |prediction − truth| over valid texels; per map, then batch mean.
torch::Tensor masked_l1(const torch::Tensor& prediction, const torch::Tensor& truth, const torch::Tensor& mask);

// Mean weight·|prediction − truth| over valid texels, same averaging: Eq. 8
// with `weight` from edge_weight().
torch::Tensor weighted_l1(const torch::Tensor& prediction, const torch::Tensor& truth, const torch::Tensor& mask,
                          const torch::Tensor& weight);

// Eq. 5: KL(N(mu, exp(logvar)) ‖ N(0, I)), summed over dimensions, batch mean.
torch::Tensor kl_divergence(const torch::Tensor& mu, const torch::Tensor& logvar);

}  // namespace furrow

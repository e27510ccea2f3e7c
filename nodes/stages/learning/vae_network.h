#pragma once
// The VAE as a libtorch module (paper Fig. 3). Internal to the learning
// library: only its .cpp files include this (torch costs ~30 s per TU).
#include <torch/torch.h>

#include "nodes/stages/learning/principal_components.h"
#include "nodes/stages/learning/torch_state.h"
#include "nodes/stages/learning/vae_options.h"

namespace furrow {

struct VaeOutput {
  torch::Tensor reconstruction, mu, logvar;
};

class VaeNetImpl : public torch::nn::Module {
 public:
  // `rng` draws dropout masks and the reparameterisation's noise while
  // training (undefined: libtorch's process-wide generator).
  explicit VaeNetImpl(const VaeArchitecture& a, at::Generator rng = {});
  // x: N×1×S×S in tanh's range. Returns (mu, logvar), each N×latent.
  std::pair<torch::Tensor, torch::Tensor> encode(const torch::Tensor& x);
  // z: N×latent -> N×1×S×S in (-1, 1).
  torch::Tensor decode(const torch::Tensor& z);
  // Eq. 6: z = mu + exp(logvar/2)·eps while training, z = mu otherwise.
  VaeOutput forward(const torch::Tensor& x);
  // With a linear path: starts it at the training maps' principal
  // components (one scale for every direction) and silences the decoder's
  // convolutions, so training begins at PCA's reconstruction and refines it.
  void start_linear_path(const PrincipalComponents& pc);
  // The linear path's parameters and all the others (empty / all without one).
  std::vector<torch::Tensor> linear_path_parameters() const;
  std::vector<torch::Tensor> convolutional_parameters() const;
  const VaeArchitecture& architecture() const { return arch_; }

 private:
  VaeArchitecture arch_;
  at::Generator rng_;
  torch::nn::Sequential encoder_{nullptr}, decoder_{nullptr};
  torch::nn::Linear to_mu_{nullptr}, to_logvar_{nullptr}, from_latent_{nullptr};
  torch::nn::Linear linear_encoder_{nullptr}, linear_decoder_{nullptr};  // architecture().linear_path
  int bottleneck_channels_ = 0;
};
TORCH_MODULE(VaeNet);

}  // namespace furrow

#pragma once
// Batch norm that, inside a data-parallel training's WholeBatchScope,
// normalises by the whole batch's statistics: the ranks' per-channel sums
// are summed (RankGroup::sum), in the forward pass for the mean and
// variance and in the backward pass for the gradient's two batch sums
// (internal: libtorch). Alone it is nn::BatchNorm's computation, call for
// call, with its parameter and buffer names, so a saved model or
// checkpoint reads the same either way.
#include <torch/torch.h>

namespace furrow {

class SharedBatchNormImpl : public torch::nn::Module {
 public:
  explicit SharedBatchNormImpl(int64_t channels);
  // [N, C] or [N, C, H, W].
  torch::Tensor forward(const torch::Tensor& x);

  torch::Tensor weight, bias, running_mean, running_var, num_batches_tracked;

 private:
  static constexpr double kMomentum = 0.1, kEps = 1e-5;  // nn::BatchNorm's defaults
};
TORCH_MODULE(SharedBatchNorm);

}  // namespace furrow

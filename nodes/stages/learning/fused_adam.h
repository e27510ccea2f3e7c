#pragma once
// libtorch's Adam with its step fused into one pass over each parameter.
// torch::optim::Adam (1.13) updates a parameter in eight tensor operations
// (two for each moment, a square root, a division and an add for the
// denominator, then addcdiv), each a pass over the parameter, the moments
// or a temporary: at 256², 7 million parameters, about 11 ms of a 155 ms
// training step. This one reads the gradient, the parameter and the two
// moments once and writes the three once, with the same formula, options
// and state (AdamParamState: checkpoints written by either load in the
// other). Weight decay and AMSGrad are not fused: step() refuses a group
// that sets them (Furrow's training uses neither).
//
//   FusedAdam opt(groups, torch::optim::AdamOptions(1e-4));   // as torch::optim::Adam
//
// Internal to the learning library (includes libtorch).
#include <torch/torch.h>

namespace furrow {

class FusedAdam : public torch::optim::Adam {
 public:
  using torch::optim::Adam::Adam;
  torch::Tensor step(LossClosure closure = nullptr) override;
};

}  // namespace furrow

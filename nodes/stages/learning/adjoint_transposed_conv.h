#pragma once
// A 2-D transposed convolution computed as the adjoint of the strided
// convolution it undoes: forward is that convolution's input gradient,
// backward its forward pass (input gradient) and its weight gradient. The
// same function, parameters and initial draws as torch::nn::ConvTranspose2d
// (this is one, with another forward), on the kernels libtorch 1.13 runs
// fastest on a CPU: it has oneDNN (MKL-DNN) kernels for convolutions and
// their gradients, but runs a transposed convolution's forward and backward
// through im2col + GEMM + col2im (slow_conv_transpose2d).
//
// Measured on the decoder's six layers at 256², batch 6, one thread, forward
// + backward: 62 ms against 130 ms for nn::ConvTranspose2d (the layer at 32²
// -> 64²: 12.4 ms against 38.9 ms, both in a Python prototype of the same
// calls); results agree to float rounding (there: output within 3e-6,
// weight gradients within 9e-6 of their largest; test_learning checks it).
//
//   decoder->push_back(AdjointConvTranspose2d(nn::ConvTranspose2dOptions(in, out, 5).stride(2).padding(2).output_padding(1)));
//
// Internal to the learning library (includes libtorch).
#include <torch/torch.h>

namespace furrow {

// y = conv_transpose2d(x, weight, bias, stride, padding, output_padding)
// for one group and no dilation, by the adjoint (see above).
torch::Tensor adjoint_conv_transpose2d(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias,
                                       torch::IntArrayRef stride, torch::IntArrayRef padding, torch::IntArrayRef output_padding);

class AdjointConvTranspose2dImpl : public torch::nn::ConvTranspose2dImpl {
 public:
  // Throws std::invalid_argument for groups or dilation other than 1.
  explicit AdjointConvTranspose2dImpl(const torch::nn::ConvTranspose2dOptions& options);
  torch::Tensor forward(const torch::Tensor& input);
  // ConvTranspose2d's forward takes an optional output size; this one does
  // not, so Sequential must not append one (public: Sequential's holder
  // asks, and only Module befriends it).
  bool _forward_has_default_args() override { return false; }
};
TORCH_MODULE(AdjointConvTranspose2d);

}  // namespace furrow

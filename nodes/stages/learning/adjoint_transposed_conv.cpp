#include "nodes/stages/learning/adjoint_transposed_conv.h"

#include <stdexcept>

namespace furrow {

namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

std::vector<int64_t> ints(const torch::IValue& v) { return v.toIntVector(); }

// The strided convolution whose adjoint the layer is: from the layer's
// output (N × out × Ho × Wo) to its input (N × in × H × W), with the
// layer's weight (in × out × k × k), which is that convolution's weight
// layout (out-channels of the convolution first).
struct AdjointFunction : public torch::autograd::Function<AdjointFunction> {
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias,
                               std::vector<int64_t> stride, std::vector<int64_t> padding, std::vector<int64_t> output_padding) {
    const int64_t kh = weight.size(2), kw = weight.size(3);
    const int64_t ho = (x.size(2) - 1) * stride[0] - 2 * padding[0] + kh + output_padding[0];
    const int64_t wo = (x.size(3) - 1) * stride[1] - 2 * padding[1] + kw + output_padding[1];
    // Only its sizes and options are read: the convolution's input
    // gradient does not depend on the input's values.
    const torch::Tensor shape_of_output = torch::empty({x.size(0), weight.size(1), ho, wo}, x.options());
    torch::Tensor y = std::get<0>(at::convolution_backward(x.contiguous(), shape_of_output, weight, c10::nullopt, stride, padding, {1, 1},
                                                           false, {0, 0}, 1, {true, false, false}));
    if (bias.defined()) y.add_(bias.view({1, -1, 1, 1}));
    ctx->save_for_backward({x, weight});
    ctx->saved_data["stride"] = stride;
    ctx->saved_data["padding"] = padding;
    ctx->saved_data["has_bias"] = bias.defined();
    return y;
  }

  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &x = saved[0], &weight = saved[1];
    const torch::Tensor gy = grads[0].contiguous();
    const auto stride = ints(ctx->saved_data["stride"]), padding = ints(ctx->saved_data["padding"]);
    torch::Tensor gx, gw, gb;
    if (ctx->needs_input_grad(0)) gx = at::convolution(gy, weight, c10::nullopt, stride, padding, {1, 1}, false, {0, 0}, 1);
    if (ctx->needs_input_grad(1))
      gw = std::get<1>(at::convolution_backward(x.contiguous(), gy, weight, c10::nullopt, stride, padding, {1, 1}, false, {0, 0}, 1,
                                                {false, true, false}));
    if (ctx->saved_data["has_bias"].toBool() && ctx->needs_input_grad(2)) gb = gy.sum({0, 2, 3});
    return {gx, gw, gb, torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor adjoint_conv_transpose2d(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias,
                                       torch::IntArrayRef stride, torch::IntArrayRef padding, torch::IntArrayRef output_padding) {
  return AdjointFunction::apply(x, weight, bias, stride.vec(), padding.vec(), output_padding.vec());
}

AdjointConvTranspose2dImpl::AdjointConvTranspose2dImpl(const torch::nn::ConvTranspose2dOptions& o) : torch::nn::ConvTranspose2dImpl(o) {
  if (o.groups() != 1) throw std::invalid_argument("AdjointConvTranspose2d: one group only");
  const auto d = *o.dilation();
  if (d[0] != 1 || d[1] != 1) throw std::invalid_argument("AdjointConvTranspose2d: no dilation");
}

torch::Tensor AdjointConvTranspose2dImpl::forward(const torch::Tensor& input) {
  const auto& p = c10::get<torch::ExpandingArray<2>>(options.padding());
  return adjoint_conv_transpose2d(input, weight, bias, *options.stride(), *p, *options.output_padding());
}

}  // namespace furrow

#include "nodes/stages/learning/shared_batch_norm.h"

#include "nodes/stages/learning/channel_sums.h"
#include "nodes/stages/learning/rank_group.h"
#include "nodes/stages/learning/whole_batch.h"

namespace furrow {

namespace {
using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// [N, C, S] of a contiguous float tensor [N, C, ...].
struct Shape {
  int64_t n, c, s;
};
Shape shape_of(const torch::Tensor& x) {
  TORCH_CHECK(x.scalar_type() == torch::kFloat && x.is_contiguous(), "whole-batch batch norm takes contiguous float tensors");
  return {x.size(0), x.size(1), x.numel() / std::max<int64_t>(1, x.size(0) * x.size(1))};
}
// f(c0, c1) over the channels, on libtorch's intra-op threads (a channel's
// sums are one thread's, in one order: the same bits for any thread count).
template <class F>
void over_channels(int64_t channels, const F& f) {
  at::parallel_for(0, channels, 1, f);
}
torch::Tensor doubles(const std::vector<double>& v, size_t from, size_t count) {
  return torch::from_blob(const_cast<double*>(v.data() + from), {int64_t(count)}, torch::kDouble).clone();
}

// Batch norm over the whole batch of a data-parallel training. Rank r's
// loss is the mean over its share, the batch's is the shares' weighted sum
// (weight λ_r), and the engine later sums the ranks' gradients times λ_r:
// so the backward pass returns the whole batch's gradient divided by λ_r.
// Batch norm's cost is memory traffic: each pass reads the activations
// once (channel_sums.h; libtorch's fused eval-mode batch norm for the
// output) and no normalised copy is kept.
class WholeBatchNorm : public torch::autograd::Function<WholeBatchNorm> {
 public:
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& input, const torch::Tensor& weight, const torch::Tensor& bias,
                               const torch::Tensor& running_mean, const torch::Tensor& running_var, RankGroup* group, double share,
                               double momentum, double eps) {
    const torch::Tensor x = input.contiguous();
    const Shape d = shape_of(x);
    // The share's Σx and Σx² per channel and its count, summed over the ranks.
    std::vector<double> sums(size_t(2 * d.c + 1));
    over_channels(
        d.c, [&](int64_t c0, int64_t c1) { channel_sums(x.data_ptr<float>(), d.n, d.c, d.s, c0, c1, sums.data(), sums.data() + d.c); });
    sums.back() = double(d.n * d.s);
    group->sum(sums);
    const double count = sums.back();
    const torch::Tensor mean = doubles(sums, 0, size_t(d.c)) / count;
    const torch::Tensor var = (doubles(sums, size_t(d.c), size_t(d.c)) / count - mean * mean).clamp_min(0);
    const torch::Tensor invstd = (var + eps).rsqrt();
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      y = torch::batch_norm(x, weight, bias, mean.to(torch::kFloat), var.to(torch::kFloat), /*training=*/false, 0, eps, false);
      // As nn::BatchNorm: the unbiased variance into the running one.
      running_mean.mul_(1 - momentum).add_(mean.to(running_mean.scalar_type()) * momentum);
      running_var.mul_(1 - momentum).add_((var * (count / std::max(1.0, count - 1))).to(running_var.scalar_type()) * momentum);
    }
    ctx->save_for_backward({x, weight, mean, invstd});
    ctx->saved_data["group"] = reinterpret_cast<int64_t>(group);
    ctx->saved_data["share"] = share;
    ctx->saved_data["count"] = count;
    return y;
  }

  // With g = dLoss_r/dy and x̂ = (x - mean)·invstd, the whole batch's
  // gradient over λ_r is w·invstd·(g - A/(λ_r N) - x̂·C/(λ_r N)), A and C
  // the ranks' λ-weighted sums of Σg and Σg·x̂; written in x so that no x̂ is made.
  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor& x = saved[0];
    const torch::Tensor weight = saved[1].to(torch::kDouble), &mean = saved[2], &invstd = saved[3];
    auto* group = reinterpret_cast<RankGroup*>(ctx->saved_data["group"].toInt());
    const double share = ctx->saved_data["share"].toDouble(), count = ctx->saved_data["count"].toDouble();
    const torch::Tensor g = grads[0].contiguous();
    const Shape d = shape_of(x);
    std::vector<double> sums(size_t(2 * d.c));
    over_channels(d.c, [&](int64_t c0, int64_t c1) {
      channel_sums_of_product(g.data_ptr<float>(), x.data_ptr<float>(), d.n, d.c, d.s, c0, c1, sums.data(), sums.data() + d.c);
    });
    const torch::Tensor local_bias = doubles(sums, 0, size_t(d.c));                                             // Σg
    const torch::Tensor local_weight = (doubles(sums, size_t(d.c), size_t(d.c)) - mean * local_bias) * invstd;  // Σ g·x̂
    const torch::Tensor mine = torch::cat({local_bias, local_weight}) * share;  // this rank's share of the batch's two sums
    std::vector<double> weighted(mine.data_ptr<double>(), mine.data_ptr<double>() + mine.numel());
    group->sum(weighted);
    const torch::Tensor a = doubles(weighted, 0, size_t(d.c)), c = doubles(weighted, size_t(d.c), size_t(d.c));
    const torch::Tensor scale = weight * invstd;
    const torch::Tensor slope = scale * invstd * c / (share * count);
    const torch::Tensor offset = scale * a / (share * count) - mean * slope;
    const torch::Tensor scale_f = scale.to(torch::kFloat), slope_f = slope.to(torch::kFloat), offset_f = offset.to(torch::kFloat);
    torch::Tensor dx = torch::empty_like(x);
    over_channels(d.c, [&](int64_t c0, int64_t c1) {
      scaled_minus_line(g.data_ptr<float>(), x.data_ptr<float>(), d.n, d.c, d.s, c0, c1, scale_f.data_ptr<float>(),
                        slope_f.data_ptr<float>(), offset_f.data_ptr<float>(), dx.data_ptr<float>());
    });
    const auto f = saved[1].scalar_type();
    return {dx,
            local_weight.to(f),
            local_bias.to(f),
            torch::Tensor(),
            torch::Tensor(),
            torch::Tensor(),
            torch::Tensor(),
            torch::Tensor(),
            torch::Tensor()};
  }
};
}  // namespace

SharedBatchNormImpl::SharedBatchNormImpl(int64_t channels) {
  // nn::BatchNorm's names, order and starting values.
  weight = register_parameter("weight", torch::ones({channels}));
  bias = register_parameter("bias", torch::zeros({channels}));
  running_mean = register_buffer("running_mean", torch::zeros({channels}));
  running_var = register_buffer("running_var", torch::ones({channels}));
  num_batches_tracked = register_buffer("num_batches_tracked", torch::tensor(0, torch::dtype(torch::kLong)));
}

torch::Tensor SharedBatchNormImpl::forward(const torch::Tensor& x) {
  if (is_training()) num_batches_tracked += 1;
  const WholeBatch* whole = current_whole_batch();
  if (!whole || !whole->group || !is_training())
    return torch::batch_norm(x, weight, bias, running_mean, running_var, is_training(), kMomentum, kEps,
                             at::globalContext().userEnabledCuDNN());
  return WholeBatchNorm::apply(x, weight, bias, running_mean, running_var, whole->group, whole->weight, kMomentum, kEps);
}

}  // namespace furrow

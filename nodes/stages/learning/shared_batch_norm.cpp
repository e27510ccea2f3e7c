#include "nodes/stages/learning/shared_batch_norm.h"

#include "nodes/stages/learning/rank_group.h"
#include "nodes/stages/learning/whole_batch.h"

namespace furrow {

namespace {
using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// Every dimension but the channels' (1).
std::vector<int64_t> reduced_dims(const torch::Tensor& x) {
  std::vector<int64_t> dims{0};
  for (int64_t d = 2; d < x.dim(); ++d) dims.push_back(d);
  return dims;
}
// A per-channel [C] tensor shaped to broadcast against x.
torch::Tensor per_channel(const torch::Tensor& v, const torch::Tensor& x) {
  std::vector<int64_t> shape(size_t(x.dim()), 1);
  shape[1] = v.size(0);
  return v.view(shape);
}
// [a..., b...] summed over the ranks, as two float64 tensors of the channels.
std::pair<torch::Tensor, torch::Tensor> summed(RankGroup& group, const torch::Tensor& a, const torch::Tensor& b, double extra,
                                               double* extra_sum) {
  torch::Tensor both = torch::cat({a.to(torch::kDouble), b.to(torch::kDouble), torch::full({1}, extra, torch::kDouble)}).contiguous();
  std::vector<double> v(both.data_ptr<double>(), both.data_ptr<double>() + both.numel());
  group.sum(v);
  const int64_t c = a.size(0);
  const torch::Tensor s = torch::tensor(v, torch::kDouble);
  if (extra_sum) *extra_sum = v.back();
  return {s.narrow(0, 0, c), s.narrow(0, c, c)};
}

// Batch norm over the whole batch of a data-parallel training. Rank r's
// loss is the mean over its share, the batch's is the shares' weighted sum
// (weight λ_r), and the engine later sums the ranks' gradients times λ_r:
// so the backward pass returns the whole batch's gradient divided by λ_r.
// Each pass uses libtorch's own kernels where it can (one pass for the
// share's mean and variance, the fused eval-mode batch norm for the output)
// and keeps no normalised copy: batch norm's cost is memory traffic.
class WholeBatchNorm : public torch::autograd::Function<WholeBatchNorm> {
 public:
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias,
                               const torch::Tensor& running_mean, const torch::Tensor& running_var, RankGroup* group, double share,
                               double momentum, double eps) {
    const auto dims = reduced_dims(x);
    const double n = double(x.numel() / x.size(1));
    const auto [var_r, mean_r] = torch::var_mean(x, dims, /*unbiased=*/false);
    // The shares' sums of x and x² (from their means and variances), summed over the ranks.
    const torch::Tensor m = mean_r.to(torch::kDouble), v = var_r.to(torch::kDouble);
    double count = 0;
    const auto [s1, s2] = summed(*group, m * n, (v + m * m) * n, n, &count);
    const torch::Tensor mean = s1 / count, var = (s2 / count - mean * mean).clamp_min(0);
    const torch::Tensor invstd = (var + eps).rsqrt();
    const auto f = x.scalar_type();
    torch::Tensor y;
    {
      torch::NoGradGuard no_grad;
      y = torch::batch_norm(x, weight, bias, mean.to(f), var.to(f), /*training=*/false, 0, eps, false);
      // As nn::BatchNorm: the unbiased variance into the running one.
      running_mean.mul_(1 - momentum).add_(mean.to(running_mean.scalar_type()) * momentum);
      running_var.mul_(1 - momentum).add_((var * (count / std::max(1.0, count - 1))).to(running_var.scalar_type()) * momentum);
    }
    ctx->save_for_backward({x, weight, mean.to(f), invstd.to(f)});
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
    const torch::Tensor &x = saved[0], &weight = saved[1], &mean = saved[2], &invstd = saved[3];
    auto* group = reinterpret_cast<RankGroup*>(ctx->saved_data["group"].toInt());
    const double share = ctx->saved_data["share"].toDouble(), count = ctx->saved_data["count"].toDouble();
    const torch::Tensor& g = grads[0];
    const auto dims = reduced_dims(x);
    const torch::Tensor local_bias = g.sum(dims);
    const torch::Tensor local_weight = ((g * x).sum(dims) - mean * local_bias) * invstd;  // Σ g·x̂
    const auto [a, c] = summed(*group, local_bias * share, local_weight * share, 0, nullptr);
    const auto f = x.scalar_type();
    const torch::Tensor scale = weight * invstd;
    const torch::Tensor k2 = (scale * invstd * (c / (share * count)).to(f));
    const torch::Tensor k1 = scale * (a / (share * count)).to(f) - mean * k2;
    torch::Tensor dx = g * per_channel(scale, x);
    dx.sub_(per_channel(k1, x)).sub_(x * per_channel(k2, x));
    return {
        dx, local_weight, local_bias, torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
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

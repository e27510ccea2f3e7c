#include "nodes/stages/learning/fused_adam.h"

#include <cmath>
#include <memory>

namespace furrow {

namespace {
// One parameter's update, in float as libtorch's (its scalars cast to the
// tensor's type), element by element.
void fused_update(float* __restrict p, const float* __restrict g, float* __restrict m, float* __restrict v, int64_t n, float b1,
                  float b2, float one_minus_b1, float one_minus_b2, float sqrt_bc2, float eps, float step_size) {
  for (int64_t i = 0; i < n; ++i) {
    const float gi = g[i];
    const float mi = m[i] * b1 + one_minus_b1 * gi;
    const float vi = v[i] * b2 + one_minus_b2 * gi * gi;
    m[i] = mi, v[i] = vi;
    p[i] -= step_size * (mi / (std::sqrt(vi) / sqrt_bc2 + eps));
  }
}

bool fusable(const torch::Tensor& t) { return t.is_contiguous() && t.scalar_type() == torch::kFloat && t.device().is_cpu(); }
}  // namespace

torch::Tensor FusedAdam::step(LossClosure closure) {
  torch::NoGradGuard no_grad;
  torch::Tensor loss;
  if (closure) {
    at::AutoGradMode enable_grad(true);
    loss = closure();
  }
  for (auto& group : param_groups_) {
    const auto& o = static_cast<const torch::optim::AdamOptions&>(group.options());
    if (o.weight_decay() != 0 || o.amsgrad()) {
      throw std::invalid_argument("FusedAdam: weight decay and AMSGrad are not fused; use torch::optim::Adam");
    }
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      const torch::Tensor grad = p.grad().contiguous();
      auto key = c10::guts::to_string(p.unsafeGetTensorImpl());
      auto it = state_.find(key);
      if (it == state_.end()) {
        auto s = std::make_unique<torch::optim::AdamParamState>();
        s->step(0);
        s->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        s->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        it = state_.emplace(key, std::move(s)).first;
      }
      auto& s = static_cast<torch::optim::AdamParamState&>(*it->second);
      s.step(s.step() + 1);
      const double b1 = std::get<0>(o.betas()), b2 = std::get<1>(o.betas());
      const double bc1 = 1 - std::pow(b1, double(s.step())), bc2 = 1 - std::pow(b2, double(s.step()));
      const double step_size = o.lr() / bc1;
      torch::Tensor& m = s.exp_avg();
      torch::Tensor& v = s.exp_avg_sq();
      if (!fusable(p) || !fusable(grad) || !fusable(m) || !fusable(v)) {
        // The library's formula, operation by operation.
        m.mul_(b1).add_(grad, 1 - b1);
        v.mul_(b2).addcmul_(grad, grad, 1 - b2);
        p.addcdiv_(m, (v.sqrt() / std::sqrt(bc2)).add_(o.eps()), -step_size);
        continue;
      }
      fused_update(p.data_ptr<float>(), grad.data_ptr<float>(), m.data_ptr<float>(), v.data_ptr<float>(), p.numel(), float(b1), float(b2),
                   float(1 - b1), float(1 - b2), float(std::sqrt(bc2)), float(o.eps()), float(step_size));
    }
  }
  return loss;
}

}  // namespace furrow

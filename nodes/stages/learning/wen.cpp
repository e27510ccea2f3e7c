// train_wen / wen_predict: the WEN (Eq. 10) as a libtorch MLP.
#include "nodes/stages/learning/wen.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "nodes/stages/learning/fused_adam.h"
#include "nodes/stages/learning/shared_batch_norm.h"
#include "nodes/stages/learning/torch_state.h"
#include "nodes/stages/learning/training_loop.h"
#include "nodes/stages/learning/whole_batch.h"

namespace furrow {

namespace nn = torch::nn;

namespace {

class WenNetImpl : public nn::Module {
 public:
  explicit WenNetImpl(const WenArchitecture& a, at::Generator rng = {}) {
    if (a.inputs < 1 || a.latent < 1 || a.hidden < 1 || a.layers < 1) throw std::invalid_argument("WEN: sizes must be positive");
    if (a.dropout < 0 || a.dropout >= 1) throw std::invalid_argument("WEN dropout must be in [0, 1)");
    body_ = nn::Sequential();
    int in = a.inputs;
    for (int l = 0; l < a.layers; ++l) {
      body_->push_back(nn::Linear(in, a.hidden));
      body_->push_back(SharedBatchNorm(a.hidden));  // nn::BatchNorm1d alone; the whole batch's with ranks
      body_->push_back(nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2)));
      if (a.dropout > 0) body_->push_back(SeededDropout(a.dropout, rng));
      in = a.hidden;
    }
    body_->push_back(nn::Linear(in, a.latent));  // to the latent space, no activation
    register_module("body", body_);
  }
  torch::Tensor forward(const torch::Tensor& x) { return body_->forward(x); }

 private:
  nn::Sequential body_{nullptr};
};
TORCH_MODULE(WenNet);

torch::Tensor rows_tensor(const Eigen::MatrixXf& m) {
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = m;
  return torch::from_blob(const_cast<float*>(r.data()), {r.rows(), r.cols()}, torch::kFloat).clone();
}

Eigen::MatrixXf to_eigen(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous();
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r(c.size(0), c.size(1));
  std::memcpy(r.data(), c.data_ptr<float>(), size_t(c.numel()) * sizeof(float));
  return r;
}

torch::Tensor standardised(const TrainedWen& w, const Eigen::MatrixXf& features) {
  const Eigen::MatrixXf z = (features.rowwise() - w.feature_mean.transpose()).array().rowwise() / w.feature_sd.transpose().array();
  return rows_tensor(z);
}

}  // namespace

TrainedWen train_wen(const Eigen::MatrixXf& features, const Eigen::MatrixXf& latents, const WenTrainOptions& o,
                     const TrainingHooks& hooks) {
  if (features.rows() != latents.rows())
    throw std::invalid_argument(fmt::format("WEN: {} feature vectors but {} latent vectors", features.rows(), latents.rows()));
  if (features.rows() < 2) throw std::invalid_argument("WEN training needs at least 2 samples");
  if (o.batch < 2) throw std::invalid_argument("WEN batch size must be at least 2 (batch norm)");
  if (!features.allFinite() || !latents.allFinite()) throw std::invalid_argument("WEN: features or latents are not finite");
  TrainedWen r;
  r.arch = o.arch;
  r.arch.inputs = int(features.cols());
  r.arch.latent = int(latents.cols());
  r.feature_mean = features.colwise().mean().transpose();
  r.feature_sd = ((features.rowwise() - r.feature_mean.transpose()).array().square().colwise().mean()).sqrt().transpose();
  for (auto& s : r.feature_sd) s = std::max(s, 1e-8f);  // constant components stay 0

  if (o.ensemble < 1) throw std::invalid_argument("WEN ensemble must have at least 1 member");
  if (o.schedule != "constant" && o.schedule != "cosine")
    throw std::invalid_argument("WEN learning-rate schedule '" + o.schedule + "' is neither 'constant' nor 'cosine'");
  if (o.input_noise < 0 || o.noisy_inputs < 0 || o.noisy_inputs > features.cols())
    throw std::invalid_argument(fmt::format("WEN: input noise {} on {} of {} inputs", o.input_noise, o.noisy_inputs, features.cols()));
  const int64_t noisy = o.noisy_inputs;
  auto lock = lock_training();
  TorchThreads threads(o.threads);
  const torch::Tensor x = standardised(r, features), y = rows_tensor(latents);
  std::unique_ptr<RankGroup> group;  // one for every member: a FileStore joins its ranks once
  if (o.parallel.ranks > 1) group = std::make_unique<RankGroup>(o.parallel);
  for (int member = 0; member < o.ensemble; ++member) {
    const uint64_t seed = o.seed + uint64_t(member);
    at::Generator rng = training_generator(seed);
    WenNet net{nullptr};
    {
      auto building = lock_network_construction();
      torch::manual_seed(seed);
      net = WenNet(r.arch, rng);
    }
    FusedAdam opt(net->parameters(), torch::optim::AdamOptions(o.learning_rate));
    Checkpoint c;
    c.shuffle.seed(seed);
    // Each member its own checkpoint: an interrupted ensemble resumes at the
    // member and epoch it had reached.
    const std::string name = member == 0 ? "wen" : fmt::format("wen_{}", member);
    load_checkpoint(hooks.checkpoint_dir, name, *net, opt, rng, c);
    if (group) group->broadcast(*net);
    EpochLoopOptions loop;
    loop.group = group.get();
    loop.samples = x.size(0);
    loop.batch = o.batch, loop.epochs = o.epochs, loop.max_loss = o.max_loss, loop.checkpoint_name = name;
    // The hooks see one run of ensemble × epochs epochs.
    const int offset = member * o.epochs;
    TrainingHooks h = hooks;
    if (hooks.on_batch) h.on_batch = [&](int e, int b, int bs, double l) { hooks.on_batch(offset + e, b, bs, l); };
    if (hooks.on_epoch) h.on_epoch = [&](EpochStats e) { e.epoch += offset, hooks.on_epoch(e); };
    run_epochs(loop, *net, opt, rng, c, h, [&](const torch::Tensor& idx, double progress) {
      if (o.schedule == "cosine") {
        // Set from the progress alone, so a resumed run steps as an unbroken one.
        const double rate = 0.5 * o.learning_rate * (1 + std::cos(M_PI * progress / double(o.epochs)));
        for (auto& g : opt.param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(rate);
      }
      torch::Tensor batch = x.index_select(0, idx);
      if (o.input_noise > 0 && noisy) {
        // Drawn for the whole batch, this rank's rows taken (WholeBatchScope): a rank's noise is one process's.
        const int64_t n = batch.size(0);
        const torch::Tensor noise = this_ranks_rows(torch::randn(whole_batch_shape({n, noisy}), rng, torch::kFloat), n) * o.input_noise;
        batch = torch::cat({batch.narrow(1, 0, noisy) + noise, batch.narrow(1, noisy, batch.size(1) - noisy)}, 1);
      }
      // Eq. 10: the L2 distance between the latent and its prediction, batch mean.
      const auto loss = (net->forward(batch) - y.index_select(0, idx)).norm(2, {1}).mean();
      return BatchLoss{loss, loss.item<double>(), 0.0};
    });
    r.states.push_back(save_state(*net));
    for (EpochStats e : c.history) e.epoch += offset, r.history.push_back(e);
  }
  return r;
}

struct LoadedWen::Impl {
  TrainedWen wen;  // the standardisation and the architecture
  std::vector<WenNet> nets;
};

LoadedWen::LoadedWen(const TrainedWen& wen) : impl_(std::make_unique<Impl>()) {
  if (wen.states.empty()) throw std::invalid_argument("WEN: the model has no trained network");
  impl_->wen.arch = wen.arch, impl_->wen.feature_mean = wen.feature_mean, impl_->wen.feature_sd = wen.feature_sd;
  for (const std::string& state : wen.states) {
    WenNet net{nullptr};
    {
      auto building = lock_network_construction();  // initial weights are drawn, then overwritten
      net = WenNet(wen.arch);
    }
    load_state(*net, state);
    net->eval();
    impl_->nets.push_back(net);
  }
}

LoadedWen::~LoadedWen() = default;

Eigen::MatrixXf LoadedWen::predict(const Eigen::MatrixXf& features) const {
  const TrainedWen& wen = impl_->wen;
  if (features.cols() != wen.arch.inputs)
    throw std::invalid_argument(fmt::format("WEN: feature vectors have {} values, the network takes {}", features.cols(), wen.arch.inputs));
  torch::NoGradGuard no_grad;
  TorchThreads threads(1);  // the same numbers whatever ran before on this thread
  const torch::Tensor x = standardised(wen, features);
  torch::Tensor sum;
  for (WenNet net : impl_->nets) {  // a module holder: a shared pointer to the network
    const torch::Tensor z = net->forward(x);
    sum = sum.defined() ? sum + z : z;
  }
  return to_eigen(sum / double(impl_->nets.size()));
}

Eigen::MatrixXf wen_predict(const TrainedWen& wen, const Eigen::MatrixXf& features) {
  if (features.cols() != wen.arch.inputs)
    throw std::invalid_argument(fmt::format("WEN: feature vectors have {} values, the network takes {}", features.cols(), wen.arch.inputs));
  return LoadedWen(wen).predict(features);
}

}  // namespace furrow

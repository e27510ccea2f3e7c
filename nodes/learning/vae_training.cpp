// train_vae: Adam on Eq. 9 with the edge-aware (Eq. 8) or plain (Eq. 7) L1,
// a checkpoint after every epoch, resumable, deterministic for a seed and a
// thread count.
#include "nodes/learning/vae_training.h"

#include <fmt/format.h>

#include <algorithm>

#include "nodes/learning/map_losses.h"
#include "nodes/learning/map_tensors.h"
#include "nodes/learning/torch_state.h"
#include "nodes/learning/training_loop.h"
#include "nodes/learning/vae_network.h"

namespace furrow {

namespace {

void check_inputs(const MapSet& train, const VaeTrainOptions& o) {
  check_architecture(o.arch);
  if (train.size != o.arch.size)
    throw std::invalid_argument(fmt::format("the maps are {0}×{0}, the VAE is built for {1}×{1}", train.size, o.arch.size));
  if (train.count() < 2) throw std::invalid_argument("VAE training needs at least 2 maps");
  if (o.batch < 2) throw std::invalid_argument("VAE batch size must be at least 2 (batch norm)");
  if (o.epochs < 1) throw std::invalid_argument("VAE epochs must be at least 1");
  if (o.loss != "edge" && o.loss != "l1") throw std::invalid_argument("VAE loss '" + o.loss + "' is neither 'edge' nor 'l1'");
}

}  // namespace

TrainedVae train_vae(const MapSet& train, const VaeTrainOptions& o, const TrainingHooks& hooks) {
  check_inputs(train, o);
  auto lock = lock_training();
  TorchThreads threads(o.threads);
  at::Generator rng = training_generator(o.seed);
  VaeNet net{nullptr};
  {
    auto building = lock_network_construction();
    torch::manual_seed(o.seed);
    net = VaeNet(o.arch, rng);
  }
  // The linear path steps slower: Adam moves every weight by about the
  // learning rate per step, and the principal directions' weights are
  // ~1/size each, so the convolutions' rate would scramble them in a few
  // steps (measured: the loss from PCA's start rose fivefold in an epoch).
  std::vector<torch::optim::OptimizerParamGroup> groups;
  groups.emplace_back(net->convolutional_parameters(), std::make_unique<torch::optim::AdamOptions>(o.learning_rate));
  if (o.arch.linear_path)
    groups.emplace_back(net->linear_path_parameters(),
                        std::make_unique<torch::optim::AdamOptions>(o.learning_rate * o.linear_path_learning_rate_scale));
  torch::optim::Adam opt(std::move(groups), torch::optim::AdamOptions(o.learning_rate));

  Checkpoint c;
  c.shuffle.seed(o.seed);
  load_checkpoint(hooks.checkpoint_dir, "vae", *net, opt, rng, c);
  const torch::Tensor mask = masks_tensor(train);
  const MapEncoding encoding = fit_map_encoding(train, o.map_encoding, o.map_range, o.map_knee);
  const torch::Tensor x = maps_tensor(train, encoding) * mask;
  if (o.arch.linear_path && c.epoch == 0) {
    const torch::Tensor rows = x.reshape({x.size(0), -1}).contiguous();
    const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> m(rows.data_ptr<float>(), rows.size(0), rows.size(1));
    net->start_linear_path(principal_components(m, o.arch.latent));
  }
  // Eq. 8's weights, once per map, from the truth divided by the map range
  // (linear): the companding into tanh's range is a numerical device and
  // would shrink a furrow's edges toward the fine detail's (measured: the
  // weights then barely told them apart).
  MapEncoding linear;
  linear.kind = "linear", linear.range = encoding.range;
  const torch::Tensor edge_weights = edge_weight(maps_tensor(train, linear) * mask, mask, o.alpha);

  EpochLoopOptions loop;
  loop.samples = int64_t(train.count());
  loop.batch = o.batch, loop.epochs = o.epochs, loop.max_loss = o.max_loss, loop.checkpoint_name = "vae";
  run_epochs(loop, *net, opt, rng, c, hooks, [&](const torch::Tensor& idx, double progress) {
    const auto xb = x.index_select(0, idx), mb = mask.index_select(0, idx);
    const VaeOutput out = net->forward(xb);
    const auto recon = o.loss == "edge" ? weighted_l1(out.reconstruction, xb, mb, edge_weights.index_select(0, idx))
                                        : masked_l1(out.reconstruction, xb, mb);
    const auto kl = kl_divergence(out.mu, out.logvar);
    // KL warm-up: its weight ramps from 0 to kl_weight over the first
    // kl_warmup epochs, so the encoder learns to use the latent before the
    // prior pulls it in (otherwise small data collapses onto the prior).
    const double ramp = o.kl_warmup > 0 ? std::min(1.0, progress / o.kl_warmup) : 1.0;
    return BatchLoss{o.w_recon * recon + ramp * o.kl_weight * kl, recon.item<double>(), kl.item<double>()};
  });
  TrainedVae r;
  r.arch = o.arch;
  r.encoding = encoding;
  r.state = save_state(*net);
  r.history = c.history;
  return r;
}

}  // namespace furrow

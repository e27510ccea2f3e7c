// train_vae: Adam on Eq. 9 with the edge-aware (Eq. 8) or plain (Eq. 7) L1,
// a checkpoint after every epoch, resumable, deterministic for a seed and a
// thread count.
#include "nodes/stages/learning/vae_training.h"

#include <fmt/format.h>

#include <algorithm>
#include <deque>
#include <future>

#include "nodes/stages/learning/fused_adam.h"
#include "nodes/stages/learning/map_losses.h"
#include "nodes/stages/learning/map_tensors.h"
#include "nodes/stages/learning/principal_components.h"
#include "nodes/stages/learning/torch_state.h"
#include "nodes/stages/learning/training_loop.h"
#include "nodes/stages/learning/vae_network.h"

namespace furrow {

namespace {

void check_inputs(const MapSource& train, const VaeTrainOptions& o) {
  check_architecture(o.arch);
  if (train.size() != o.arch.size)
    throw std::invalid_argument(fmt::format("the maps are {0}×{0}, the VAE is built for {1}×{1}", train.size(), o.arch.size));
  if (train.count() < 2) throw std::invalid_argument("VAE training needs at least 2 maps");
  if (o.batch < 2) throw std::invalid_argument("VAE batch size must be at least 2 (batch norm)");
  if (o.epochs < 1) throw std::invalid_argument("VAE epochs must be at least 1");
  if (o.loss != "edge" && o.loss != "l1") throw std::invalid_argument("VAE loss '" + o.loss + "' is neither 'edge' nor 'l1'");
}

// Reads batches of maps, the next one on a second thread while the current
// one trains. What it returns depends only on the indices asked for, so
// training is as deterministic as with every map in memory.
class BatchReader {
 public:
  explicit BatchReader(const MapSource& source) : source_(source) {}
  ~BatchReader() {
    for (auto& p : pending_) p.maps.wait();
  }
  // The training loop announces batch b + 1 before it asks for batch b.
  void fetch_ahead(std::vector<size_t> indices) {
    while (pending_.size() >= 2) pending_.front().maps.wait(), pending_.pop_front();
    auto maps = std::async(std::launch::async, [this, indices] { return read_maps(source_, indices); });
    pending_.push_back(Pending{std::move(indices), std::move(maps)});
  }
  MapSet read(const std::vector<size_t>& indices) {
    if (!pending_.empty() && pending_.front().indices == indices) {
      Pending p = std::move(pending_.front());
      pending_.pop_front();
      return p.maps.get();  // rethrows what the reader threw
    }
    return read_maps(source_, indices);  // an epoch's first batch: nobody announced it
  }

 private:
  struct Pending {
    std::vector<size_t> indices;
    std::future<MapSet> maps;
  };
  const MapSource& source_;
  std::deque<Pending> pending_;
};

std::vector<size_t> as_indices(const torch::Tensor& idx) {
  const auto a = idx.contiguous();
  const int64_t* p = a.data_ptr<int64_t>();
  return std::vector<size_t>(p, p + a.numel());
}

}  // namespace

TrainedVae train_vae(const MapSet& train, const VaeTrainOptions& o, const TrainingHooks& hooks) {
  return train_vae(MapSetSource(train), o, hooks);
}

TrainedVae train_vae(const MapSource& train, const VaeTrainOptions& o, const TrainingHooks& hooks) {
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
  FusedAdam opt(std::move(groups), torch::optim::AdamOptions(o.learning_rate));

  Checkpoint c;
  c.shuffle.seed(o.seed);
  load_checkpoint(hooks.checkpoint_dir, "vae", *net, opt, rng, c);
  const MapEncoding encoding = fit_map_encoding(train, o.map_encoding, o.map_range, o.map_knee);
  if (o.arch.linear_path && c.epoch == 0) {
    // At most 1,000 maps (evenly strided) in memory at once, whatever the
    // data set's size: the components of a thousand maps are as good a start.
    const MapSet sample = read_maps(train, strided_indices(train.count(), 1000));
    const torch::Tensor xs = maps_tensor(sample, encoding) * masks_tensor(sample);
    const torch::Tensor rows = xs.reshape({xs.size(0), -1}).contiguous();
    const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> m(rows.data_ptr<float>(), rows.size(0), rows.size(1));
    net->start_linear_path(principal_components(m, o.arch.latent));
  }
  // Eq. 8's weights from the truth divided by the map range (linear): the
  // companding into tanh's range is a numerical device and would shrink a
  // furrow's edges toward the fine detail's (measured: the weights then
  // barely told them apart).
  MapEncoding linear;
  linear.kind = "linear", linear.range = encoding.range;

  // Ranks start alike (one seed, the same data) and stay so (one gradient
  // sum); the broadcast makes sure of the start.
  std::unique_ptr<RankGroup> group;
  if (o.parallel.ranks > 1) {
    group = std::make_unique<RankGroup>(o.parallel);
    group->broadcast(*net);
  }
  BatchReader reader(train);
  EpochLoopOptions loop;
  loop.group = group.get();
  loop.samples = int64_t(train.count());
  loop.batch = o.batch, loop.epochs = o.epochs, loop.max_loss = o.max_loss, loop.checkpoint_name = "vae";
  loop.next_batch = [&](const std::vector<int64_t>& next) { reader.fetch_ahead(std::vector<size_t>(next.begin(), next.end())); };
  run_epochs(loop, *net, opt, rng, c, hooks, [&](const torch::Tensor& idx, double progress) {
    const MapSet batch = reader.read(as_indices(idx));
    const torch::Tensor mb = masks_tensor(batch), xb = maps_tensor(batch, encoding) * mb;
    const VaeOutput out = net->forward(xb);
    const auto recon = o.loss == "edge" ? weighted_l1(out.reconstruction, xb, mb, edge_weight(maps_tensor(batch, linear) * mb, mb, o.alpha))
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

#pragma once
// The epoch loop the VAE and the WEN share (internal: libtorch): shuffling,
// batches, the loss check, Adam steps, per-epoch statistics and checkpoints.
#include <functional>
#include <string>
#include <torch/torch.h>
#include <vector>

#include "nodes/stages/learning/rank_group.h"
#include "nodes/stages/learning/torch_state.h"

namespace furrow {

struct BatchLoss {
  torch::Tensor total;     // what is minimised
  double recon = 0, kl = 0;  // reported terms
};

struct EpochLoopOptions {
  int64_t samples = 0;
  int batch = 2;
  int epochs = 1;
  double max_loss = 1e8;
  std::string checkpoint_name;  // "vae", "wen"
  // Called with the next batch's samples before the current batch's loss
  // (none after an epoch's last batch), for a reader to fetch ahead.
  std::function<void(const std::vector<int64_t>& next)> next_batch;
  // Data-parallel: each batch (the same on every rank: one seed) is cut
  // into the ranks' shares (rank_share), `loss_of` gets this rank's, the
  // gradients and reported terms are summed over the ranks weighted by the
  // shares, and only rank 0 writes the checkpoint. A batch where a share
  // would be a single sample is skipped on every rank (batch norm). Null: alone.
  RankGroup* group = nullptr;
};

// Trains epochs c.epoch + 1 .. epochs: each shuffles the samples with
// c.shuffle, cuts batches (a last batch of one sample is skipped: batch norm
// cannot train on it), calls `loss_of(indices, progress)` (progress: epochs
// done so far, fractional, e.g. 2.5 halfway through the third) and steps the optimizer;
// after each epoch appends to c.history, writes the checkpoint and reports.
void run_epochs(const EpochLoopOptions& o, torch::nn::Module& net, torch::optim::Optimizer& optimizer, at::Generator& rng, Checkpoint& c,
                const TrainingHooks& hooks, const std::function<BatchLoss(const torch::Tensor& indices, double progress)>& loss_of);

}  // namespace furrow

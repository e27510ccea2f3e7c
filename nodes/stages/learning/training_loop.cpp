#include "nodes/stages/learning/training_loop.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>

#include "nodes/stages/learning/whole_batch.h"

namespace furrow {

void run_epochs(const EpochLoopOptions& o, torch::nn::Module& net, torch::optim::Optimizer& optimizer, at::Generator& rng, Checkpoint& c,
                const TrainingHooks& hooks, const std::function<BatchLoss(const torch::Tensor& indices, double progress)>& loss_of) {
  const int64_t n = o.samples;
  const int batches = int((n + o.batch - 1) / o.batch);
  if (c.epoch > 0 && c.epoch < o.epochs && hooks.on_resume) hooks.on_resume(c.epoch);
  for (int epoch = c.epoch + 1; epoch <= o.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    net.train();
    std::vector<int64_t> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), c.shuffle);
    double sum_loss = 0, sum_recon = 0, sum_kl = 0;
    int used = 0, samples = 0;
    // Batch b's samples; empty for a last batch of one (of one per rank).
    const int64_t least = 2 * int64_t(o.group ? o.group->ranks() : 1);
    auto samples_of = [&](int b) {
      const int64_t lo = int64_t(b) * o.batch, hi = std::min<int64_t>(n, lo + o.batch);
      return hi - lo < least ? std::vector<int64_t>{} : std::vector<int64_t>(order.begin() + lo, order.begin() + hi);
    };
    // Where this rank's share of a batch lies in it (all of it alone).
    auto range_of = [&](const std::vector<int64_t>& batch) {
      return o.group ? rank_share(long(batch.size()), o.group->rank(), o.group->ranks()) : std::pair<long, long>{0, long(batch.size())};
    };
    auto share_of = [&](const std::vector<int64_t>& batch) {
      const auto [lo, hi] = range_of(batch);
      return std::vector<int64_t>(batch.begin() + lo, batch.begin() + hi);
    };
    for (int b = 0; b < batches; ++b) {
      const std::vector<int64_t> batch = samples_of(b);
      if (batch.empty()) continue;
      if (hooks.check_cancelled) hooks.check_cancelled();
      if (o.next_batch && b + 1 < batches)
        if (std::vector<int64_t> next = samples_of(b + 1); !next.empty()) o.next_batch(share_of(next));
      const std::vector<int64_t> mine = share_of(batch);
      // With ranks the layers see the whole batch (batch norm's statistics,
      // per-sample draws: whole_batch.h) through the forward and the backward pass.
      std::optional<WholeBatchScope> whole;
      if (o.group)
        whole.emplace(WholeBatch{int64_t(batch.size()), range_of(batch).first, double(mine.size()) / double(batch.size()), o.group});
      const BatchLoss l = loss_of(torch::tensor(mine), double(epoch - 1) + double(b) / double(batches));
      std::vector<double> terms{l.total.item<double>(), l.recon, l.kl};
      if (o.group) {  // the whole batch's loss, checked on every rank alike
        optimizer.zero_grad();
        l.total.backward();
        o.group->sum_gradients(net, double(mine.size()) / double(batch.size()), terms);
        check_loss(terms[0], o.max_loss, epoch, b + 1, hooks.checkpoint_dir, c.epoch);
      } else {
        check_loss(terms[0], o.max_loss, epoch, b + 1, hooks.checkpoint_dir, c.epoch);
        optimizer.zero_grad();
        l.total.backward();
      }
      optimizer.step();
      const double loss = terms[0];
      sum_loss += loss, sum_recon += terms[1], sum_kl += terms[2];
      ++used, samples += int(batch.size());
      if (hooks.on_batch) hooks.on_batch(epoch, b + 1, batches, loss);
    }
    EpochStats e;
    e.epoch = epoch;
    // With ranks, batch norm's running statistics and the generators need
    // no evening out: every rank computed them from the whole batch.
    if (o.group) {  // every rank's time, for the reports
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::vector<double> all = o.group->gather({seconds, o.group->take_communication_seconds()});
      for (size_t r = 0; r + 1 < all.size(); r += 2) e.ranks.push_back({all[r], all[r + 1]});
    }
    const double k = std::max(1, used);
    e.loss = sum_loss / k, e.recon = sum_recon / k, e.kl = sum_kl / k;
    e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    e.samples_per_second = e.seconds > 0 ? samples / e.seconds : 0;
    c.history.push_back(e);
    c.epoch = epoch;
    if (!hooks.checkpoint_dir.empty() && (!o.group || o.group->rank() == 0))
      save_checkpoint(hooks.checkpoint_dir, o.checkpoint_name, net, optimizer, rng, c);
    if (hooks.on_epoch) hooks.on_epoch(e);
  }
}

}  // namespace furrow

#pragma once
// What the layers of a data-parallel training see of the whole batch while
// a rank trains on its share (internal: libtorch). The training loop opens
// a WholeBatchScope around each batch's forward and backward; inside it,
// batch norm normalises by the whole batch's statistics (SharedBatchNorm)
// and random draws per sample (dropout, the VAE's noise) are drawn for the
// whole batch and this rank's rows taken. So N ranks compute what one
// process computes on the whole batch, but for floating-point order.
// Outside a scope (one process) the helpers below give the share's own
// shape and the tensor itself, so the layers draw what they always drew.
//
//   WholeBatchScope scope({batch, first, double(mine) / batch, &group});
//   auto keep = this_ranks_rows(torch::empty(whole_batch_shape(x.sizes())).bernoulli_(q, rng), x.size(0));
#include <torch/torch.h>
#include <vector>

namespace furrow {

class RankGroup;

struct WholeBatch {
  int64_t batch = 0;  // samples in the whole batch
  int64_t first = 0;  // this rank's first sample in it
  double weight = 1;  // this rank's share of it (samples / batch)
  RankGroup* group = nullptr;
};

// The batch this thread trains a share of; null outside a scope.
const WholeBatch* current_whole_batch();

class WholeBatchScope {
 public:
  explicit WholeBatchScope(const WholeBatch& w);
  ~WholeBatchScope();
  WholeBatchScope(const WholeBatchScope&) = delete;
  WholeBatchScope& operator=(const WholeBatchScope&) = delete;

 private:
  const WholeBatch* previous_;
  WholeBatch mine_;
};

// `local` (this rank's tensor's shape) with the whole batch's sample count first.
std::vector<int64_t> whole_batch_shape(at::IntArrayRef local);
// This rank's rows of a tensor drawn for the whole batch.
torch::Tensor this_ranks_rows(const torch::Tensor& whole, int64_t rows);

}  // namespace furrow

#include "nodes/stages/learning/whole_batch.h"

namespace furrow {

namespace {
// Forward and backward of a CPU training run on the thread that called them.
thread_local const WholeBatch* current = nullptr;
}  // namespace

const WholeBatch* current_whole_batch() { return current; }

WholeBatchScope::WholeBatchScope(const WholeBatch& w) : previous_(current), mine_(w) { current = &mine_; }
WholeBatchScope::~WholeBatchScope() { current = previous_; }

std::vector<int64_t> whole_batch_shape(at::IntArrayRef local) {
  std::vector<int64_t> shape(local.begin(), local.end());
  if (current && !shape.empty()) shape[0] = current->batch;
  return shape;
}

torch::Tensor this_ranks_rows(const torch::Tensor& whole, int64_t rows) { return current ? whole.narrow(0, current->first, rows) : whole; }

}  // namespace furrow

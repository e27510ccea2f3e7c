#pragma once
// The ranks of a data-parallel training (internal: libtorch's c10d over
// Gloo): joined once through a FileStore, then one sum per batch of every
// gradient and the batch's loss terms: through shared memory when every
// rank runs on one machine, else one Gloo all-reduce of a flat buffer.
#include <filesystem>
#include <memory>
#include <torch/torch.h>

#include "nodes/stages/learning/data_parallel.h"
#include "nodes/stages/learning/shared_memory_sum.h"

namespace furrow {

class RankGroup {
 public:
  // Blocks until every rank has joined (or the timeout passes: throws).
  explicit RankGroup(const DataParallel& p);
  ~RankGroup();
  RankGroup(const RankGroup&) = delete;
  RankGroup& operator=(const RankGroup&) = delete;

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  // Every gradient of `net` and each of `terms` replaced by the ranks' sum
  // of it times `weight` (this rank's share of the batch): the gradient of
  // the whole batch's mean loss when each rank's is of its share's mean.
  void sum_gradients(torch::nn::Module& net, double weight, std::vector<double>& terms);
  // `net`'s parameters and buffers made rank 0's.
  void broadcast(torch::nn::Module& net);
  // `values` replaced by their sums over the ranks (a few numbers: batch
  // norm's per-channel sums, SharedBatchNorm).
  void sum(std::vector<double>& values);
  // Every rank's `mine` (the same length on each), rank after rank.
  std::vector<double> gather(const std::vector<double>& mine);
  // Seconds spent in the gradient all-reduce since the last call.
  double take_communication_seconds();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  // Rank 0 makes the shared memory, the others open it, then its name goes.
  std::unique_ptr<SharedMemorySum> open_shared(const std::filesystem::path& file, size_t n, size_t terms);
  int rank_ = 0, ranks_ = 1, timeout_seconds_ = 600;
  double communication_seconds_ = 0;
};

}  // namespace furrow

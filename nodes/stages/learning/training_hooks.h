#pragma once
// What a training loop reports and where it keeps its checkpoints, shared by
// the VAE and the WEN (plain types, no libtorch).
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace furrow {

struct EpochStats {
  int epoch = 0;             // 1-based
  double loss = 0;           // mean total loss over the epoch's batches
  double recon = 0, kl = 0;  // VAE terms (recon unweighted); WEN: recon is the L2 term, kl 0
  double seconds = 0;        // wall time of the epoch
  double samples_per_second = 0;
  // Data-parallel: each rank's epoch seconds and the part of them spent in
  // the gradient all-reduce, rank 0 first (empty alone). For reports only:
  // neither checkpointed nor in the model.
  struct RankTime {
    double seconds = 0, communication_seconds = 0;
  };
  std::vector<RankTime> ranks;
};

struct TrainingHooks {
  // Where the checkpoint lives (one file, rewritten atomically after every
  // epoch); a run that finds one there resumes after its epoch. Empty: none.
  std::filesystem::path checkpoint_dir;
  std::function<void(const EpochStats&)> on_epoch;
  std::function<void(int epoch, int batch, int batches, double loss)> on_batch;
  // A checkpoint was found: training goes on after `epoch`.
  std::function<void(int epoch)> on_resume;
  // Called before every batch; throws to stop (the checkpoint stays).
  std::function<void()> check_cancelled;
};

// A loss that became NaN, infinite or larger than the limit: names the epoch
// and batch, and says which checkpoint was kept.
struct TrainingError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace furrow

#pragma once
// libtorch plumbing shared by the learning stages (internal: only the
// learning library's .cpp files include it).
#include <torch/torch.h>

#include <filesystem>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "nodes/learning/training_hooks.h"

namespace furrow {

// A module's parameters and buffers as bytes in a small format of our own
// (name, dtype, shape, data per tensor, in registration order), so that a
// trained model is a plain value whose bytes, and hash, depend only on its
// weights.
std::string save_state(torch::nn::Module& module);
// Throws std::runtime_error when names, shapes or types do not match.
void load_state(torch::nn::Module& module, const std::string& bytes);

// Training uses libtorch's process-wide random generator (dropout) and
// thread count, so trainings run one at a time in a process: this lock,
// held for a whole training, keeps each deterministic for its seed and
// thread count however many nodes run in parallel.
std::unique_lock<std::mutex> lock_training();

// Sets libtorch's intra-op thread count for a scope, then restores it.
class TorchThreads {
 public:
  explicit TorchThreads(int threads);
  ~TorchThreads();
  TorchThreads(const TorchThreads&) = delete;
  TorchThreads& operator=(const TorchThreads&) = delete;

 private:
  int previous_;
};

// Everything a training loop needs to resume exactly where it stopped.
struct Checkpoint {
  int epoch = 0;  // epochs finished
  std::vector<EpochStats> history;
  std::mt19937_64 shuffle;
};

// Writes model, optimizer, libtorch's generator state and `c` to
// dir/<name>.ckpt through a temporary file and a rename.
void save_checkpoint(const std::filesystem::path& dir, const std::string& name, torch::nn::Module& model,
                     torch::optim::Optimizer& optimizer, const Checkpoint& c);
// Restores them when dir/<name>.ckpt exists; false when there is none.
bool load_checkpoint(const std::filesystem::path& dir, const std::string& name, torch::nn::Module& model,
                     torch::optim::Optimizer& optimizer, Checkpoint& c);

// Throws TrainingError when `loss` is NaN, infinite or above `limit`.
void check_loss(double loss, double limit, int epoch, int batch, const std::filesystem::path& checkpoint_dir, int kept_epoch);

}  // namespace furrow

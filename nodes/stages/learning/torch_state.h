#pragma once
// libtorch plumbing shared by the learning stages (internal: only the
// learning library's .cpp files include it).
#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <filesystem>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "nodes/stages/learning/training_hooks.h"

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

// libtorch draws initial weights from its process-wide generator. Networks
// are built under this lock (a training seeds that generator first), so a
// network built by another node at the same time cannot shift a training's
// draws. Everything random after construction (dropout masks, the VAE's
// noise) comes from the training's own generator (see SeededDropout).
std::unique_lock<std::mutex> lock_network_construction();

// A generator of a training's own, seeded.
at::Generator training_generator(uint64_t seed);

// Dropout drawing its masks from a given generator (nn::Dropout uses the
// process-wide one, which other nodes may draw from concurrently).
class SeededDropoutImpl : public torch::nn::Module {
 public:
  SeededDropoutImpl(double p, at::Generator generator) : p_(p), generator_(std::move(generator)) {}
  torch::Tensor forward(const torch::Tensor& x);

 private:
  double p_;
  at::Generator generator_;
};
TORCH_MODULE(SeededDropout);

// Sets libtorch's intra-op thread count for a scope (and OpenBLAS's to one
// while any such scope is open, where OpenBLAS is the BLAS), then restores
// both. Every libtorch computation of the learning stages, training and
// inference, runs inside one: a result must not depend on what the calling
// thread or the process did before (measured: the VAE's latents of the same
// maps differed between a cold demo run and a warm one when encoded outside).
// OpenBLAS's count is process-wide, so it is counted, not saved per scope:
// set to one by the first scope to open, restored by the last to close, and
// scopes on other threads never see it change under them.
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

// Writes model, optimizer, the training generator's state and `c` to
// dir/<name>.ckpt through a temporary file and a rename.
void save_checkpoint(const std::filesystem::path& dir, const std::string& name, torch::nn::Module& model,
                     torch::optim::Optimizer& optimizer, at::Generator& rng, const Checkpoint& c);
// Restores them when dir/<name>.ckpt exists; false when there is none.
bool load_checkpoint(const std::filesystem::path& dir, const std::string& name, torch::nn::Module& model,
                     torch::optim::Optimizer& optimizer, at::Generator& rng, Checkpoint& c);

// Throws TrainingError when `loss` is NaN, infinite or above `limit`.
void check_loss(double loss, double limit, int epoch, int batch, const std::filesystem::path& checkpoint_dir, int kept_epoch);

}  // namespace furrow

#pragma once
// Training the wrinkle VAE (paper section 5.1, Eq. 4-9) on a stack of maps,
// and using it: plain in/out (MapSet, Eigen), libtorch inside the .cpp only.
//
//   VaeTrainOptions o;
//   o.arch.size = 128;
//   o.epochs = 20;
//   TrainedVae vae = train_vae(train_maps, o, hooks);   // a MapSet or a MapSource
//   Eigen::MatrixXf z = vae_encode(vae, test_maps);     // latent means
//   std::vector<float> back = vae_decode(vae, z);       // displacement units
#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "nodes/stages/learning/data_parallel.h"
#include "nodes/stages/learning/map_encoding.h"
#include "nodes/stages/learning/map_set.h"
#include "nodes/stages/learning/map_source.h"
#include "nodes/stages/learning/training_hooks.h"
#include "nodes/stages/learning/vae_options.h"

namespace furrow {

struct VaeTrainOptions {
  VaeArchitecture arch;
  std::string loss = "edge";   // "edge": edge-aware L1 (Eq. 8); "l1": plain L1 (Eq. 7)
  double alpha = 1000;         // Eq. 8's α, on maps divided by the map range (largest |value| → 1)
  double w_recon = 100;        // Eq. 9
  // The defaults are what Furrow's graphs train with on a CPU budget
  // (graphs/lib/learn.yaml says why); graphs/paper.yaml sets the paper's.
  double kl_weight = 1e-4;                        // multiplies the KL term (the paper: 1)
  double kl_warmup = 4;                           // epochs over which the KL weight ramps up from 0 (0: none, the paper)
  double learning_rate = 1e-3;                    // Adam (the paper: 1e-4)
  double linear_path_learning_rate_scale = 0.01;  // the linear path's rate, relative
  int batch = 6;
  int epochs = 12;  // the paper: 50
  uint64_t seed = 1;
  int threads = 1;             // libtorch intra-op threads
  // How maps enter the network (see map_encoding.h): "asinh" or "linear";
  // range 0: the training maps' largest |value|; knee 0: their RMS.
  std::string map_encoding = "asinh";
  double map_range = 0, map_knee = 0;
  double max_loss = 1e8;       // a larger batch loss counts as exploding
  DataParallel parallel;       // several processes training together (data_parallel.h); alone by default
};

struct TrainedVae {
  VaeArchitecture arch;
  MapEncoding encoding;
  std::string state;           // parameters and buffers (see torch_state.h)
  std::vector<EpochStats> history;
};

// Reads the training maps from `train` a batch at a time (the next batch on a
// second thread while one trains), so memory is bounded by the batch, not by
// the data set; two passes before the first epoch: the encoding's range and
// knee over all maps, and (linear path) the principal components of at most
// 1,000 of them, evenly strided.
TrainedVae train_vae(const MapSource& train, const VaeTrainOptions& options, const TrainingHooks& hooks = {});
TrainedVae train_vae(const MapSet& train, const VaeTrainOptions& options, const TrainingHooks& hooks = {});

// Latent means (N × latent) of the maps, the network in inference mode, read
// a chunk at a time; `logvar` receives the log-variances when given.
Eigen::MatrixXf vae_encode(const TrainedVae& vae, const MapSource& maps, Eigen::MatrixXf* logvar = nullptr);
Eigen::MatrixXf vae_encode(const TrainedVae& vae, const MapSet& maps, Eigen::MatrixXf* logvar = nullptr);
// The number of trained parameters (weights and biases; batch norm's
// running statistics are buffers, not counted) of a VAE of this architecture.
int64_t vae_parameter_count(const VaeArchitecture& a);

// Maps (N × size × size, displacement units) decoded from latents (N × latent).
std::vector<float> vae_decode(const TrainedVae& vae, const Eigen::MatrixXf& latents);

// The VAE restored once, for a frame at a time (vae_decode restores it from
// its saved state on every call). decode() gives vae_decode's numbers.
class LoadedVae {
 public:
  explicit LoadedVae(const TrainedVae& vae);
  ~LoadedVae();
  LoadedVae(const LoadedVae&) = delete;
  LoadedVae& operator=(const LoadedVae&) = delete;
  std::vector<float> decode(const Eigen::MatrixXf& latents) const;
  int size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow

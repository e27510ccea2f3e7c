#pragma once
// The Wrinkle Embedding Network (paper section 5.1, Eq. 10): fully connected
// layers from a face's [identity, expression] vector to the VAE's latent
// space. Plain in/out (Eigen), libtorch inside the .cpp only.
//
//   WenTrainOptions o;
//   o.epochs = 75;
//   TrainedWen wen = train_wen(features, latents, o, hooks);  // rows are samples
//   Eigen::MatrixXf z = wen_predict(wen, new_features);       // then vae_decode
#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "nodes/stages/learning/data_parallel.h"
#include "nodes/stages/learning/training_hooks.h"

namespace furrow {

struct WenArchitecture {
  int inputs = 0;       // identity + expression components
  int latent = 128;     // the VAE's latent size
  // The defaults are what Furrow's graphs train (graphs/lib/learn.yaml says
  // why); graphs/paper.yaml sets the paper's.
  int hidden = 256;    // width of each hidden layer (the paper: 1024)
  int layers = 3;      // hidden layers, each Linear, BN, LeakyReLU(0.2), dropout (the paper: 4)
  double dropout = 0;  // the paper keeps 0.8 (dropout 0.2)
};

struct WenTrainOptions {
  WenArchitecture arch;          // inputs and latent are taken from the data
  double learning_rate = 1e-3;   // Adam
  // "constant" (the paper) or "cosine": the rate falls from learning_rate to
  // 0 over the epochs, by half a cosine wave.
  std::string schedule = "constant";
  int batch = 32;     // the paper: 12
  int epochs = 1000;  // the paper: 75
  // Networks trained alike from seeds seed, seed + 1, ...; the prediction is
  // their mean (1: the paper's single network).
  int ensemble = 1;
  // Gaussian noise of this SD (standardised units) added to the first
  // `noisy_inputs` features of every training batch: for the identity, so
  // that the network cannot tell a few dozen training people apart by
  // directions of identity no new face shares, and learns what varies
  // smoothly with identity instead (0: the paper's plain regression).
  double input_noise = 0.5;
  int noisy_inputs = 0;
  uint64_t seed = 1;
  int threads = 1;
  double max_loss = 1e8;
  DataParallel parallel;  // several processes training together (data_parallel.h); alone by default
};

struct TrainedWen {
  WenArchitecture arch;
  // Features are standardised with the training set's mean and spread: the
  // fitted weights' components differ in scale by orders of magnitude.
  Eigen::VectorXf feature_mean, feature_sd;
  std::vector<std::string> states;   // one per member of the ensemble
  std::vector<EpochStats> history;   // member after member
};

// features: N × inputs, latents: N × latent (the VAE encoder's means).
TrainedWen train_wen(const Eigen::MatrixXf& features, const Eigen::MatrixXf& latents, const WenTrainOptions& options,
                     const TrainingHooks& hooks = {});
// N × latent, the networks in inference mode (the members' mean).
Eigen::MatrixXf wen_predict(const TrainedWen& wen, const Eigen::MatrixXf& features);

// The WEN restored once, for a frame at a time (wen_predict restores the
// networks from their saved states on every call: most of its cost for one
// frame). predict() gives wen_predict's numbers.
class LoadedWen {
 public:
  // Throws std::invalid_argument for a model with no trained network.
  explicit LoadedWen(const TrainedWen& wen);
  ~LoadedWen();
  LoadedWen(const LoadedWen&) = delete;
  LoadedWen& operator=(const LoadedWen&) = delete;
  Eigen::MatrixXf predict(const Eigen::MatrixXf& features) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow

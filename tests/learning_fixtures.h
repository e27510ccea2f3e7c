#pragma once
// Small learning fixtures shared by the learning tests and the rank helper
// they start (tests/vae_rank_main.cpp): plain types, no libtorch.
#include <cmath>
#include <cstdint>
#include <random>

#include "nodes/stages/learning/map_set.h"
#include "nodes/stages/learning/vae_training.h"
#include "nodes/stages/learning/wen.h"

namespace furrow::test {

// Smooth stripe maps with a phase and an amplitude per map, a masked border.
inline MapSet stripe_maps(int n, int size, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  MapSet s;
  s.size = size;
  for (int i = 0; i < n; ++i) {
    const float phase = 6.28f * u(rng), amp = 0.02f + 0.03f * u(rng);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const bool valid = x > 0 && y > 0 && x < size - 1 && y < size - 1;
        s.values.push_back(valid ? amp * std::sin(0.8f * float(y) + phase) : 0.f);
        s.masks.push_back(valid ? 1 : 0);
      }
  }
  return s;
}

// The paper's small network (no linear path, dropout 0.2, KL weight 1 from
// the start), set here whatever the library's defaults are.
inline VaeTrainOptions tiny_vae(int size) {
  VaeTrainOptions o;
  o.arch.linear_path = false;
  o.arch.dropout = 0.2;
  o.kl_weight = 1, o.kl_warmup = 0;
  o.arch.size = size;
  o.arch.latent = 8;
  o.arch.base_channels = 4;
  o.arch.max_channels = 8;
  o.epochs = 3;
  o.learning_rate = 1e-3;
  o.seed = 7;
  return o;
}

// What the data-parallel test trains, alone and on two ranks: no dropout
// (its masks would fall on other samples per rank), a batch that two
// ranks share evenly, a few epochs.
inline VaeTrainOptions two_rank_vae() {
  VaeTrainOptions o = tiny_vae(16);
  o.arch.dropout = 0.2;  // drawn for the whole batch on every rank
  o.batch = 6;
  o.epochs = 4;
  return o;
}

// A WEN's data: latents linear in standardised features whose column
// scales differ wildly, as fitted weights do.
inline void linear_wen_data(Eigen::MatrixXf& x, Eigen::MatrixXf& z, int n = 120) {
  std::mt19937_64 rng(1);
  std::normal_distribution<float> n01(0, 1);
  Eigen::MatrixXf xs(n, 6), a(6, 4);
  for (int i = 0; i < xs.size(); ++i) xs.data()[i] = n01(rng);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = n01(rng);
  x = xs;
  x.col(0) *= 100.f;
  for (int k = 1; k < 6; ++k) x.col(k) *= 0.01f;
  z = xs * a;
}

// A small WEN for linear_wen_data: two hidden layers of 64, batches of 12.
inline WenTrainOptions small_wen() {
  WenTrainOptions o;
  o.arch.hidden = 64;
  o.arch.layers = 2;
  o.batch = 12;
  o.seed = 3;
  return o;
}

// What the data-parallel test trains as a WEN, alone and on two ranks:
// identity noise on two inputs (drawn per whole batch), no dropout.
inline WenTrainOptions two_rank_wen() {
  WenTrainOptions o = small_wen();
  o.arch.dropout = 0.2;
  o.epochs = 10;
  o.input_noise = 0.5;
  o.noisy_inputs = 2;
  return o;
}

}  // namespace furrow::test

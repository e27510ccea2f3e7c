// `make bench` (learning): VAE training throughput in maps per second at
// 128² and 256² with batch 6, and WEN training throughput in samples per
// second, with the default architectures, on this machine's threads.
//
//   furrow-bench-learning [threads]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <thread>

#include "nodes/learning/vae_training.h"
#include "nodes/learning/wen.h"

using namespace furrow;

namespace {

MapSet random_maps(int count, int size) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(0, 1);
  MapSet s;
  s.size = size;
  for (int i = 0; i < count; ++i) {
    const float f = 0.1f + 0.3f * u(rng), p = 6.3f * u(rng);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) s.values.push_back(0.01f * std::sin(f * float(y) + p) * std::cos(0.05f * float(x)));
  }
  return s;
}

// The best epoch after the first (which warms caches and allocators up):
// the machine's capacity, less exposed to other load than a mean.
double last_epoch_rate(const std::vector<EpochStats>& h) {
  double best = 0;
  for (size_t i = 1; i < h.size(); ++i) best = std::max(best, h[i].samples_per_second);
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : int(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("learning benchmarks, %d libtorch thread(s)\n", threads);
  for (int size : {128, 256}) for (const char* loss : {"edge", "l1"}) {
    VaeTrainOptions o;
    o.loss = loss;
    o.arch.size = size;
    o.epochs = 4;
    o.batch = 6;
    o.threads = threads;
    const TrainedVae v = train_vae(random_maps(size == 128 ? 60 : 24, size), o);
    std::printf("VAE %4d² batch 6, %-4s loss (base %d, max %d channels, latent %d): %7.1f maps/s\n", size, loss,
                o.arch.base_channels, o.arch.max_channels, o.arch.latent, last_epoch_rate(v.history));
  }
  {
    std::mt19937_64 rng(2);
    std::normal_distribution<float> n01(0, 1);
    Eigen::MatrixXf x(1200, 65), z(1200, 128);
    for (int i = 0; i < x.size(); ++i) x.data()[i] = n01(rng);
    for (int i = 0; i < z.size(); ++i) z.data()[i] = n01(rng);
    WenTrainOptions o;
    o.epochs = 2;
    o.threads = threads;
    const TrainedWen w = train_wen(x, z, o);
    std::printf("WEN 65 -> 128 (4 x 1024) batch 12: %9.1f samples/s\n", last_epoch_rate(w.history));
  }
  return 0;
}

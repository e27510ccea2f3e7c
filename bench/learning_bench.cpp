// `make bench` (learning): VAE training throughput in maps per second at
// 64² (the graphs' default size), 128² and 256² with batch 6, the median of 5 epochs, on an idle machine and with another
// process keeping one core busy (the normal case on a shared workstation or
// a cluster node), and WEN training throughput in samples per second.
//
//   furrow-bench-learning [threads]
//   furrow-bench-learning --vae-rate SIZE THREADS   one VAE figure, maps/s (bench/vae_vs_pytorch.py)
//   furrow-bench-learning --vae-parameters SIZE     the default VAE's parameter count at that size
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "nodes/stages/learning/vae_training.h"
#include "nodes/stages/learning/wen.h"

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

// The median epoch after the first (which warms caches and allocators up):
// what a user's epochs take, where the best of a few would flatter.
double last_epoch_rate(const std::vector<EpochStats>& h) {
  std::vector<double> rates;
  for (size_t i = 1; i < h.size(); ++i) rates.push_back(h[i].samples_per_second);
  if (rates.empty()) return 0;
  std::sort(rates.begin(), rates.end());
  return rates[rates.size() / 2];
}

// One other process keeping one core busy while it lives (a spinning child,
// killed by the pid this started; it also dies with the bench).
class BusyCore {
 public:
  BusyCore() {
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      volatile unsigned long spin = 0;
      for (;;) spin = spin + 1;
    }
    if (pid_ < 0) std::perror("fork");
  }
  ~BusyCore() {
    if (pid_ > 0) kill(pid_, SIGKILL), waitpid(pid_, nullptr, 0);
  }
  BusyCore(const BusyCore&) = delete;
  BusyCore& operator=(const BusyCore&) = delete;

 private:
  pid_t pid_ = -1;
};

double vae_rate(int size, const char* loss, int threads) {
  VaeTrainOptions o;  // the paper's network (no linear path), as measured before the defaults moved
  o.loss = loss;
  o.arch.size = size;
  o.arch.dropout = 0;
  o.arch.linear_path = false;
  o.epochs = 6;  // the median of epochs 2-6
  o.batch = 6;
  o.threads = threads;
  const int maps = size <= 64 ? 240 : size <= 128 ? 120 : 60;  // 10 or more steps an epoch, a few seconds
  return last_epoch_rate(train_vae(random_maps(maps, size), o).history);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--vae-parameters") {
    VaeArchitecture a;  // the paper's network, which bench/vae_vs_pytorch.py builds
    a.size = std::atoi(argv[2]);
    a.linear_path = false;
    std::printf("%lld\n", static_cast<long long>(vae_parameter_count(a)));
    return 0;
  }
  if (argc == 4 && std::string(argv[1]) == "--vae-rate") {
    std::printf("%.2f\n", vae_rate(std::atoi(argv[2]), "edge", std::atoi(argv[3])));
    return 0;
  }
  const int jobs = argc > 1 ? std::atoi(argv[1]) : int(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("learning benchmarks: VAE batch 6, edge loss (Eq. 8), the paper's architecture; threads = libtorch intra-op threads\n");
  std::printf("'one core busy': another process spins on one core for the whole measurement\n\n");
  std::printf("%6s %8s %12s %16s %8s\n", "size", "threads", "idle maps/s", "one busy maps/s", "ratio");
  std::vector<int> thread_counts = {1};
  if (jobs > 1) thread_counts.push_back(jobs);
  for (int size : {64, 128, 256})
    for (int threads : thread_counts) {
      const double idle = vae_rate(size, "edge", threads);
      double busy = 0;
      {
        BusyCore other;
        busy = vae_rate(size, "edge", threads);
      }
      std::printf("%5d² %8d %12.1f %16.1f %8.2f\n", size, threads, idle, busy, busy / idle);
      std::fflush(stdout);
    }
  std::printf("\nplain L1 (Eq. 7) at 128², %d thread(s): %.1f maps/s\n", jobs, vae_rate(128, "l1", jobs));
  {
    std::mt19937_64 rng(2);
    std::normal_distribution<float> n01(0, 1);
    Eigen::MatrixXf x(1200, 65), z(1200, 128);
    for (int i = 0; i < x.size(); ++i) x.data()[i] = n01(rng);
    for (int i = 0; i < z.size(); ++i) z.data()[i] = n01(rng);
    WenTrainOptions o;
    o.arch.hidden = 1024, o.arch.layers = 4, o.arch.dropout = 0.2, o.batch = 12;  // the paper's, as printed
    o.epochs = 4;  // the median of epochs 2-4
    o.threads = jobs;
    const TrainedWen w = train_wen(x, z, o);
    std::printf("WEN 65 -> 128 (4 x 1024) batch 12: %9.1f samples/s\n", last_epoch_rate(w.history));
  }
  return 0;
}

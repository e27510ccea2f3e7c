// `make bench` (learning): VAE training throughput in maps per second at
// 64² (the graphs' default size), 128² and 256² with batch 6, the median of 5 epochs, on an idle machine and with another
// process keeping one core busy (the normal case on a shared workstation or
// a cluster node), and WEN training throughput in samples per second; then
// data-parallel training, 2 ranks against 1 process (lines `ranks:`), and
// both with one core busy (`busy:`).
//
//   furrow-bench-learning [threads]
//   furrow-bench-learning --ranks                   the `ranks:` and `busy:` lines alone
//   furrow-bench-learning --ranks-line vae SIZE BATCH | wen BATCH   one `ranks:` line
//   furrow-bench-learning --busy-line SIZE          one `busy:` line
//   furrow-bench-learning --vae-rate SIZE THREADS [BATCH]   one VAE figure, maps/s (bench/vae_vs_pytorch.py)
//   furrow-bench-learning --wen-rate BATCH          one WEN figure, samples/s (1 thread, as the `ranks:` lines)
//   furrow-bench-learning --vae-parameters SIZE     the default VAE's parameter count at that size
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <random>
#include <signal.h>
#include <string>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "base/io/one_blas_thread.h"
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

VaeTrainOptions vae_options(int size, const char* loss, int threads, int batch = 6) {
  VaeTrainOptions o;  // the paper's network (no linear path), as measured before the defaults moved
  o.loss = loss;
  o.arch.size = size;
  o.arch.dropout = 0;
  o.arch.linear_path = false;
  o.epochs = 6;  // the median of epochs 2-6
  o.batch = batch;
  o.threads = threads;
  return o;
}
// 10 or more steps an epoch at batch 6, a few seconds.
int vae_maps(int size, int batch = 6) { return (size <= 64 ? 240 : size <= 128 ? 120 : 60) * std::max(1, batch / 6); }

double vae_rate(int size, const char* loss, int threads) {
  return last_epoch_rate(train_vae(random_maps(vae_maps(size), size), vae_options(size, loss, threads)).history);
}

WenTrainOptions wen_options(int threads) {
  WenTrainOptions o;
  o.arch.hidden = 1024, o.arch.layers = 4, o.arch.dropout = 0.2, o.batch = 12;  // the paper's, as printed
  o.epochs = 4;                                                                 // the median of epochs 2-4
  o.threads = threads;
  return o;
}
void wen_data(Eigen::MatrixXf& x, Eigen::MatrixXf& z, int rows = 1200) {
  std::mt19937_64 rng(2);
  std::normal_distribution<float> n01(0, 1);
  x.resize(rows, 65), z.resize(rows, 128);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = n01(rng);
  for (int i = 0; i < z.size(); ++i) z.data()[i] = n01(rng);
}

// One rank's training of a `ranks:` line: "vae SIZE BATCH" or "wen BATCH",
// with `p` saying which rank; 12 steps an epoch, the median of epochs 2-4.
// Gives the epochs' history (rank 0's is the line's).
std::vector<EpochStats> train_as_rank(const std::vector<std::string>& what, const DataParallel& p) {
  if (what.at(0) == "vae") {
    const int size = std::stoi(what.at(1)), batch = std::stoi(what.at(2));
    VaeTrainOptions o = vae_options(size, "edge", 1, batch);
    o.epochs = 4;
    o.parallel = p;
    return train_vae(random_maps(12 * batch, size), o).history;
  }
  WenTrainOptions o = wen_options(1);
  o.batch = std::stoi(what.at(1));
  o.parallel = p;
  Eigen::MatrixXf x, z;
  wen_data(x, z, 12 * o.batch);
  return train_wen(x, z, o).history;
}

// Samples per second of `ranks` processes × 1 thread on one global batch:
// ranks 1.. are this program again (--rank), rank 0 trains here.
double ranked_rate(const std::vector<std::string>& what, int ranks, double* communication_share) {
  static int run = 0;
  const std::string store = fmt::format("/tmp/furrow-bench-ranks-{}-{}", ::getpid(), run++);
  std::remove(store.c_str());
  std::vector<pid_t> others;
  for (int r = 1; r < ranks; ++r) {
    const pid_t pid = fork();
    if (pid == 0) {
      std::vector<std::string> args{"/proc/self/exe", "--rank", store, std::to_string(r), std::to_string(ranks)};
      args.insert(args.end(), what.begin(), what.end());
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    others.push_back(pid);
  }
  const std::vector<EpochStats> h = train_as_rank(what, DataParallel{ranks, 0, store});
  for (pid_t pid : others) waitpid(pid, nullptr, 0);
  std::remove(store.c_str());
  double seconds = 0, communication = 0;
  for (size_t i = 1; i < h.size(); ++i)
    if (!h[i].ranks.empty()) seconds += h[i].ranks[0].seconds, communication += h[i].ranks[0].communication_seconds;
  if (communication_share) *communication_share = seconds > 0 ? communication / seconds : 0;
  return last_epoch_rate(h);
}

// "ranks: vae 128² 2 vs 1, speed-up 1.82": 2 ranks × 1 thread against one
// process × 1 thread on the same global batch, side by side.
void print_ranks_line(const std::vector<std::string>& what, const std::string& name) {
  const double one = last_epoch_rate(train_as_rank(what, DataParallel{}));
  double share = 0;
  const double two = ranked_rate(what, 2, &share);
  std::printf("ranks: %s 2 vs 1, speed-up %.2f (%.1f against %.1f samples/s; all-reduce %.0f%% of rank 0's epoch)\n", name.c_str(),
              two / one, two, one, 100 * share);
  std::fflush(stdout);
}

// The paper's batches (VAE 6, WEN 12), where each rank's share is a few
// samples and a step milliseconds, and the batches data parallelism is for
// (8 and 64 times those: a step long beside the sum of its gradients and
// the optimizer step every rank takes over all the weights).
void print_ranks_lines() {
  std::printf("ranks: 2 ranks x 1 thread against 1 process x 1 thread, one global batch; the paper's networks\n");
  for (const char* batch : {"6", "48"})
    for (const char* size : {"128", "256"}) print_ranks_line({"vae", size, batch}, fmt::format("vae {}² batch {}", size, batch));
  for (const char* batch : {"12", "768", "3072"}) print_ranks_line({"wen", batch}, fmt::format("wen 4 x 1024 batch {}", batch));
}

// With one core busy (a spinning process of the bench's own): one process
// × 1 thread and 2 ranks × 1 thread, each against the 1-thread idle rate.
// The default trains on one thread (kTrainingThreadsDoc) for this case.
void print_busy_line(const char* size) {
  const std::vector<std::string> what{"vae", size, "48"};
  const double idle = last_epoch_rate(train_as_rank(what, DataParallel{}));
  double alone = 0, ranked = 0;
  {
    BusyCore other;
    alone = last_epoch_rate(train_as_rank(what, DataParallel{}));
    ranked = ranked_rate(what, 2, nullptr);
  }
  std::printf(
      "busy: vae %s² batch 48 with one core busy, against 1 thread idle (%.1f maps/s): 1 process x 1 thread %.2f (%.1f), "
      "2 ranks x 1 thread %.2f (%.1f)\n",
      size, idle, alone / idle, alone, ranked / idle, ranked);
  std::fflush(stdout);
}
void print_busy_lines() {
  for (const char* size : {"128", "256"}) print_busy_line(size);
}

}  // namespace

int main(int argc, char** argv) {
  run_with_one_blas_thread(argv);                       // what furrow does: the figures are what users get
  if (argc >= 5 && std::string(argv[1]) == "--rank") {  // one of ranked_rate's other ranks
    try {
      train_as_rank(std::vector<std::string>(argv + 5, argv + argc), DataParallel{std::atoi(argv[4]), std::atoi(argv[3]), argv[2]});
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rank %s: %s\n", argv[3], e.what());
      return 1;
    }
  }
  if (argc >= 3 && std::string(argv[1]) == "--ranks-line") {  // one: vae SIZE BATCH | wen BATCH
    const std::vector<std::string> what(argv + 2, argv + argc);
    std::string name;
    for (auto& w : what) name += (name.empty() ? "" : " ") + w;
    print_ranks_line(what, name);
    return 0;
  }
  if (argc == 3 && std::string(argv[1]) == "--busy-line") {  // one: SIZE
    print_busy_line(argv[2]);
    return 0;
  }
  if (argc == 2 && std::string(argv[1]) == "--ranks") {  // the data-parallel lines alone
    print_ranks_lines();
    print_busy_lines();
    return 0;
  }
  if (argc == 3 && std::string(argv[1]) == "--vae-parameters") {
    VaeArchitecture a;  // the paper's network, which bench/vae_vs_pytorch.py builds
    a.size = std::atoi(argv[2]);
    a.linear_path = false;
    std::printf("%lld\n", static_cast<long long>(vae_parameter_count(a)));
    return 0;
  }
  if (argc == 3 && std::string(argv[1]) == "--wen-rate") {  // one process, 1 thread, the `ranks:` lines' WEN
    std::printf("%.2f\n", last_epoch_rate(train_as_rank({"wen", argv[2]}, DataParallel{})));
    return 0;
  }
  if ((argc == 4 || argc == 5) && std::string(argv[1]) == "--vae-rate") {
    const int size = std::atoi(argv[2]), batch = argc == 5 ? std::atoi(argv[4]) : 6;
    const VaeTrainOptions o = vae_options(size, "edge", std::atoi(argv[3]), batch);
    std::printf("%.2f\n", last_epoch_rate(train_vae(random_maps(vae_maps(size, batch), size), o).history));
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
    Eigen::MatrixXf x, z;
    wen_data(x, z);
    const TrainedWen w = train_wen(x, z, wen_options(jobs));
    std::printf("WEN 65 -> 128 (4 x 1024) batch 12: %9.1f samples/s\n", last_epoch_rate(w.history));
  }
  std::printf("\n");
  print_ranks_lines();
  print_busy_lines();
  return 0;
}

// `make bench` (memory): peak RSS of VAE training as the training set grows.
// The maps sit in a disk cache as a foreach node leaves them (one entry per
// map plus the list of their keys); training reads them back the way vae.train
// does (a sequence that refers to its frames, a batch at a time) and, as the
// contrast that shows the measurement can tell, with the whole set loaded
// into memory first (what training did before it streamed).
//
// Each measurement runs in a fresh process (this program re-executed), so its
// peak RSS is its own: the parent writes the cache, the child trains one
// epoch, the parent reads the child's peak from wait4.
//
//   furrow-bench-memory                 the table
//   furrow-bench-memory --child ...     one measurement (internal)
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "graph/store/cache.h"
#include "nodes/values/float_map.h"
#include "graph/api/types/sequence.h"
#include "nodes/adapters/builtin_module.h"
#include "nodes/modules/learning/learning_values.h"
#include "nodes/stages/learning/vae_training.h"

namespace fs = std::filesystem;
using namespace furrow;

namespace {

const Key kListKey{0x6d656d6f7279ull, 1};

// Wrinkle-like maps (a few sinusoidal furrows of random direction) written
// one at a time, so the writer never holds the set either.
void write_maps(const DiskCache& cache, int count, int size) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<Key> keys;
  for (int i = 0; i < count; ++i) {
    FloatMap m(size, size, 1);
    const float f = 0.1f + 0.3f * u(rng), p = 6.3f * u(rng), a = 3.1f * u(rng);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        m.at(y, x) = 0.01f * std::sin(f * (std::cos(a) * float(x) + std::sin(a) * float(y)) + p);
    const Key k{0x6d6170ull, uint64_t(i) + 1};
    cache.store(k, m, "bench", "maps");
    keys.push_back(k);
  }
  cache.store_frames(kListKey, "float_map", keys, "bench", "maps");
}

VaeTrainOptions options(int size, bool paper) {
  VaeTrainOptions o;
  o.arch.size = size;
  o.epochs = 1;
  o.batch = 6;
  o.threads = 1;
  if (paper) {  // graphs/paper.yaml's VAE
    o.arch.dropout = 0.2, o.arch.linear_path = false, o.map_encoding = "linear", o.learning_rate = 1e-4;
    o.kl_weight = 1, o.kl_warmup = 0;
  } else {
    // The learning graphs' VAE with its linear path, narrower and at batch
    // 32 so an epoch over 4,000 maps takes a minute or two (at 256² the
    // linear path's 17M parameters make Adam's step the cost of a batch).
    o.arch.dropout = 0, o.arch.linear_path = true, o.arch.base_channels = 4, o.arch.max_channels = 32;
    o.learning_rate = 1e-3, o.batch = 32;
  }
  return o;
}

int child(const fs::path& root, int size, bool paper, bool in_memory) {
  DiskCache cache(root);
  auto seq = value_cast<Sequence>(cache.load(kListKey));
  if (!seq) {
    std::fprintf(stderr, "the bench's map list is not in %s\n", root.c_str());
    return 2;
  }
  const VaeTrainOptions o = options(size, paper);
  const SequenceMapSource source(seq);
  if (in_memory) train_vae(read_maps(source, 0, source.count()), o);
  else train_vae(source, o);
  return 0;
}

// Peak RSS (MiB) of one child measurement, or -1.
double measure(const fs::path& root, int size, bool paper, bool in_memory) {
  const std::string s = std::to_string(size);
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/proc/self/exe", "furrow-bench-memory", "--child", root.c_str(), s.c_str(), paper ? "paper" : "learn",
          in_memory ? "memory" : "stream", static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  if (pid < 0 || wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return double(ru.ru_maxrss) / 1024.0;  // KiB on Linux
}

}  // namespace

int main(int argc, char** argv) {
  builtin_registry();  // the value types' readers and writers
  if (argc == 6 && std::strcmp(argv[1], "--child") == 0)
    return child(argv[2], std::atoi(argv[3]), std::strcmp(argv[4], "paper") == 0, std::strcmp(argv[5], "memory") == 0);

  const fs::path base = fs::temp_directory_path() / fmt::format("furrow-bench-memory-{}", getpid());
  std::printf("memory benchmark: peak RSS of one VAE training epoch against the number of training maps\n");
  std::printf("maps in a disk cache as a foreach leaves them; 'streamed' = vae.train's reading, 'in memory' = the set loaded first\n\n");
  std::printf("%-40s %6s %7s %14s %14s\n", "network", "size", "maps", "streamed MiB", "in memory MiB");
  std::fflush(stdout);
  struct Row {
    const char* name;
    int size;
    bool paper;
    int maps;
    bool contrast;
  };
  const Row rows[] = {{"learning graphs' (linear path), narrow, b32", 256, false, 1000, true},
                      {"learning graphs' (linear path), narrow, b32", 256, false, 4000, true},
                      {"graphs/paper.yaml's", 1024, true, 12, false},
                      {"graphs/paper.yaml's", 1024, true, 48, false}};
  int failures = 0;
  for (const Row& r : rows) {
    const fs::path root = base / fmt::format("{}-{}", r.size, r.maps);
    {
      DiskCache cache(root);
      write_maps(cache, r.maps, r.size);
    }
    const double streamed = measure(root, r.size, r.paper, false);
    const double loaded = r.contrast ? measure(root, r.size, r.paper, true) : 0;
    failures += streamed < 0 || loaded < 0;
    std::printf("%-40s %5d² %7d %14.0f %14s\n", r.name, r.size, r.maps, streamed, r.contrast ? fmt::format("{:.0f}", loaded).c_str() : "-");
    std::fflush(stdout);
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  std::error_code ec;
  fs::remove_all(base, ec);
  if (failures) std::printf("\n%d measurement(s) failed (see the messages above)\n", failures);
  return failures ? 1 : 0;
}

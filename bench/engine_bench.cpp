// Engine benchmarks. Prints one line per figure; run with `make bench`.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "graph/cache.h"
#include "graph/graph_def.h"
#include "graph/plan.h"
#include "graph/plugin.h"
#include "graph/scheduler.h"
#include "nodes/builtin_module.h"

namespace fs = std::filesystem;
using namespace furrow;

namespace {
fs::path g_dir;

fs::path write_graph(const std::string& name, const std::string& text) {
  fs::path p = g_dir / name;
  std::ofstream(p) << text;
  return p;
}

struct Timed {
  double seconds;
  size_t computed;
};

Timed run(const fs::path& graph, const fs::path& cache_dir, int jobs) {
  GraphDef g = load_graph(graph.string());
  Plan plan = make_plan(g);
  DiskCache cache(cache_dir);
  Reporter quiet;
  RunOptions o;
  o.jobs = jobs;
  Executor ex(plan, cache, o, quiet);
  auto t0 = std::chrono::steady_clock::now();
  ex.run();
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  size_t computed = 0;
  for (auto& r : ex.results()) {
    if (r.status == NodeStatus::Failed) throw std::runtime_error("benchmark node failed: " + r.error);
    computed += r.status == NodeStatus::Computed;
  }
  return {s, computed};
}
}  // namespace

int main() {
  builtin_registry();
  load_plugins({std::string(FURROW_TEST_PLUGINS) + "/furrow_test_nodes.so"});
  g_dir = fs::temp_directory_path() / fmt::format("furrow-bench-{}", ::getpid());
  fs::create_directories(g_dir);
  fmt::print("furrow engine benchmark ({} hardware threads)\n", std::thread::hardware_concurrency());

  // 1. Per node call: a chain of 400 trivial nodes (each computes x*x + 1).
  const int chain = 400;
  std::string text = "nodes:\n  n0: {type: seq.range, params: {count: 1}}\n  s0: {type: seq.length, in: {frames: n0.values}}\n";
  text += "  c0: {type: test.sleep, params: {seconds: 0}}\n";
  for (int i = 1; i < chain; ++i) text += fmt::format("  c{}: {{type: test.sleep, in: {{x: c{}.y}}, params: {{seconds: 0}}}}\n", i, i - 1);
  auto nodes = write_graph("nodes.yaml", text);
  auto cold = run(nodes, g_dir / "c-nodes", 2);
  auto warm = run(nodes, g_dir / "c-nodes", 2);
  fmt::print("node call overhead, computed (load+plan excluded, cache write included): {:.1f} us/node over {} nodes\n",
             1e6 * cold.seconds / double(cold.computed), cold.computed);
  fmt::print("node call overhead, cached rerun (presence check only): {:.1f} us/node\n", 1e6 * warm.seconds / double(chain + 2));

  // 2. Per foreach frame: 20000 trivial frames.
  const int frames = 20000;
  auto fe = write_graph("frames.yaml", fmt::format(R"(nodes:
  r: {{type: seq.range, params: {{count: {}}}}}
  sq: {{type: test.square, foreach: x, in: {{x: r.values}}}}
)", frames));
  for (int jobs : {1, 2}) {
    auto t = run(fe, g_dir / fmt::format("c-frames-{}", jobs), jobs);
    fmt::print("foreach overhead at --jobs {}: {:.1f} us/frame over {} frames (cache write included)\n", jobs,
               1e6 * t.seconds / frames, frames);
  }
  auto tw = run(fe, g_dir / "c-frames-2", 2);
  fmt::print("foreach fully cached rerun: {:.3f} s for {} frames\n", tw.seconds, frames);

  // 3. CPU-bound foreach: 48 fractal-noise maps of 192x192, 6 octaves.
  auto cpu = write_graph("cpu.yaml", R"(nodes:
  t: {type: seq.range, params: {count: 48, step: 0.05}}
  n: {type: map.noise, foreach: z, in: {z: t.values}, params: {size: 192, octaves: 6}}
)");
  auto j1 = run(cpu, g_dir / "c-cpu-1", 1);
  auto j2 = run(cpu, g_dir / "c-cpu-2", 2);
  fmt::print("CPU-bound foreach (48 noise maps 192^2): --jobs 1 {:.2f} s, --jobs 2 {:.2f} s, speed-up {:.2f}x\n",
             j1.seconds, j2.seconds, j1.seconds / j2.seconds);
  fs::remove_all(g_dir);
  return 0;
}

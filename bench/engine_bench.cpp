// Engine benchmarks. Prints one line per figure; run with `make bench`.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <thread>
#include <vector>

#include <tbb/flow_graph.h>
#include <tbb/task_arena.h>

#include "base/io/atomic_file.h"
#include "graph/store/cache.h"
#include "graph/load/graph_def.h"
#include "graph/run/plan.h"
#include "graph/api/plugin.h"
#include "graph/run/scheduler.h"
#include "nodes/adapters/builtin_module.h"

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
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The median of `reps` calls of f() (each a fresh measurement, in seconds).
template <class F>
double median_of(int reps, F f) {
  std::vector<double> v;
  for (int r = 0; r < reps; ++r) v.push_back(f());
  return median(std::move(v));
}

// What the engine writes per computed node of the chain, done by raw
// oneTBB: a flow graph of `n` nodes in a chain, each computing x*x + 1 and
// writing an entry-sized file (synced, renamed into place, in the
// objects/<first byte>/ layout) and a recipe-sized one (unsynced), the
// engine's two writes. The engine's figure over this one is its own cost.
double raw_tbb_chain(int n, const fs::path& dir, size_t entry_bytes, size_t recipe_bytes) {
  fs::create_directories(dir / "objects");
  fs::create_directories(dir / "tmp");
  fs::create_directories(dir / "recipes");
  const std::string entry(entry_bytes, 'e'), recipe(recipe_bytes, 'r');
  std::vector<double> x(size_t(n), 0);
  tbb::task_arena arena(2);
  double seconds = 0;
  arena.execute([&] {
    tbb::flow::graph g;
    std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
    for (int i = 0; i < n; ++i)
      nodes.push_back(std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(g, [&, i](const tbb::flow::continue_msg&) {
        x[size_t(i)] = (i ? x[size_t(i - 1)] * x[size_t(i - 1)] : 0) + 1;
        // In a subfolder per key's first byte, as the engine's entries: a
        // cold cache creates ~200 of the 256 along a 400-node chain.
        const unsigned byte = (unsigned(i) * 0x9E3779B1u) >> 24;
        write_file_atomic(dir / "objects" / fmt::format("{:02x}", byte) / fmt::format("{}.frc", i), entry, dir / "tmp");
        write_file_atomic_unsynced(dir / "recipes" / fmt::format("{}.json", i), recipe);
      }));
    for (int i = 1; i < n; ++i) tbb::flow::make_edge(*nodes[size_t(i - 1)], *nodes[size_t(i)]);
    const auto t0 = std::chrono::steady_clock::now();
    nodes[0]->try_put(tbb::flow::continue_msg());
    g.wait_for_all();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  return seconds;
}

// The average size of the files under `dir` (what the engine wrote per node).
size_t mean_file_size(const fs::path& dir) {
  size_t bytes = 0, files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) bytes += e.file_size(), ++files;
  return files ? bytes / files : 0;
}
}  // namespace

int main() {
  builtin_registry();
  load_plugins({std::string(FURROW_TEST_PLUGINS) + "/furrow_test_nodes.so"});
  g_dir = fs::temp_directory_path() / fmt::format("furrow-bench-{}", ::getpid());
  fs::create_directories(g_dir);
  fmt::print("furrow engine benchmark ({} hardware threads; each figure the median of 5 runs unless it says, cold caches; {})\n",
             std::thread::hardware_concurrency(), g_dir.string());

  // 1. Per node call: a chain of 400 trivial nodes (each computes x*x + 1),
  // against raw oneTBB doing the same writes.
  const int chain = 400;
  std::string text = "nodes:\n  n0: {type: seq.range, params: {count: 1}}\n  s0: {type: seq.length, in: {frames: n0.values}}\n";
  text += "  c0: {type: test.sleep, params: {seconds: 0}}\n";
  for (int i = 1; i < chain; ++i) text += fmt::format("  c{}: {{type: test.sleep, in: {{x: c{}.y}}, params: {{seconds: 0}}}}\n", i, i - 1);
  auto nodes = write_graph("nodes.yaml", text);
  int rep = 0;
  // One cold engine run to learn what it writes, then 9 pairs: an engine
  // run, then raw oneTBB's, each pair's ratio taken on its own. The chain's
  // time is mostly the entries' syncs, which drift with the disk by ±30%
  // over a minute; side by side, the drift weighs on both of a pair alike.
  const Timed sample_run = run(nodes, g_dir / "c-nodes-sample", 2);
  const size_t computed = sample_run.computed;
  const fs::path sample = g_dir / "c-nodes-sample";
  const size_t entry_bytes = mean_file_size(sample / "objects"), recipe_bytes = mean_file_size(sample / "recipes");
  std::vector<double> engine_s, raw_s, ratios;
  for (int pair = 0; pair < 9; ++pair) {
    engine_s.push_back(run(nodes, g_dir / fmt::format("c-nodes-{}", rep++), 2).seconds);
    raw_s.push_back(raw_tbb_chain(int(computed), g_dir / fmt::format("raw-{}", rep++), entry_bytes, recipe_bytes));
    ratios.push_back(engine_s.back() / raw_s.back());
  }
  const double engine = median(engine_s), raw = median(raw_s);
  std::sort(ratios.begin(), ratios.end());
  fmt::print("node call, computed (load+plan excluded, cache writes included): {:.1f} us/node over {} nodes; raw oneTBB with "
             "the same writes ({} B entry synced, {} B recipe): {:.1f} us/node; ratio {:.2f}, the median of 9 side-by-side pairs "
             "(range {:.2f}-{:.2f}; target <= 1.2)\n",
             1e6 * engine / double(computed), computed, entry_bytes, recipe_bytes, 1e6 * raw / double(computed), median(ratios),
             ratios.front(), ratios.back());
  const double warm = median_of(5, [&] { return run(nodes, sample, 2).seconds; });
  fmt::print("node call, cached rerun (presence check only): {:.1f} us/node\n", 1e6 * warm / double(chain + 2));

  // 2. Per foreach frame: 20000 trivial frames, their entries synced once
  // at the node's end; a rerun whose frame list is gone reads and verifies
  // every frame (what a rerun after an interruption does).
  const int frames = 20000;
  auto fe = write_graph("frames.yaml", fmt::format(R"(nodes:
  r: {{type: seq.range, params: {{count: {}}}}}
  sq: {{type: test.square, foreach: x, in: {{x: r.values}}}}
)", frames));
  for (int jobs : {1, 2}) {
    const double t = median_of(5, [&] { return run(fe, g_dir / fmt::format("c-frames-{}-{}", jobs, rep++), jobs).seconds; });
    fmt::print("foreach, computed at --jobs {}: {:.1f} us/frame over {} frames (cache writes included; target <= 10)\n", jobs,
               1e6 * t / frames, frames);
  }
  const fs::path fc = g_dir / "c-frames-reuse";
  run(fe, fc, 2);
  const Plan fplan = make_plan(load_graph(fe.string()));
  Key list{};
  for (const PlanNode& pn : fplan.nodes)
    if (pn.id == "sq") list = pn.out_keys.at("y");
  const double reuse = median_of(5, [&] {
    DiskCache(fc).remove(list);
    return run(fe, fc, 2).seconds;
  });
  fmt::print("foreach, every frame verified and reused (its frame list removed): {:.1f} us/frame\n", 1e6 * reuse / frames);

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

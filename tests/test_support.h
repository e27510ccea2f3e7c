#pragma once
// Helpers shared by the engine tests: temporary folders, graph files, and an
// in-process run that returns per-node statuses.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <memory>
#include <mutex>
#include <random>
#include <string>

#include "graph/store/cache.h"
#include "graph/load/graph_def.h"
#include "graph/run/plan.h"
#include "graph/api/plugin.h"
#include "graph/run/scheduler.h"
#ifndef FURROW_ENGINE_ONLY  // the engine suite (test_engine) builds on the engine and the test nodes alone
#include "nodes/adapters/builtin_module.h"
#endif

namespace furrow::test {

namespace fs = std::filesystem;

#ifndef FURROW_ENGINE_ONLY
inline void load_all_nodes() {
  builtin_registry();
  load_plugins({std::string(FURROW_TEST_PLUGINS) + "/furrow_test_nodes.so"});
}

// Whether this build has the learning stages (cmake -DFURROW_WITH_TORCH=OFF
// leaves them out); tests that run them skip, saying so, where it does not.
inline bool built_with_learning() { return builtin_registry().find_node("vae.train") != nullptr; }
#endif
// The test node types (test.*, a plugin on the engine alone).
inline void load_test_nodes() { load_plugins({std::string(FURROW_TEST_PLUGINS) + "/furrow_test_nodes.so"}, false); }

struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("furrow-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    fs::path p = path / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
};

// The real public data (ICT-FaceKit, MediaPipe): $FURROW_DATA, else
// ../shared/data beside the project. Tests that use it skip when absent.
inline fs::path shared_data() {
  if (const char* e = std::getenv("FURROW_DATA")) return e;
  return fs::path(FURROW_SOURCE_DIR) / ".." / "shared" / "data";
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A PNG's width and height from its IHDR chunk ({0, 0} if it is not a PNG).
inline std::pair<int, int> png_size(const fs::path& p) {
  const std::string b = read_text(p);
  if (b.size() < 24 || b.compare(1, 3, "PNG") != 0) return {0, 0};
  auto be32 = [&](size_t o) {
    return int((uint32_t(uint8_t(b[o])) << 24) | (uint32_t(uint8_t(b[o + 1])) << 16) | (uint32_t(uint8_t(b[o + 2])) << 8) |
               uint32_t(uint8_t(b[o + 3])));
  };
  return {be32(16), be32(20)};
}

// The records of the cache's frame packs (graph/store/frame_pack.h) whose header
// names `node_id` (or `node_id@variant`), with their keys, in file order.
struct PackedFrame {
  Key key;
  PackedEntry at;
};
inline std::vector<PackedFrame> packed_frames(const fs::path& cache, const std::string& node_id) {
  std::vector<fs::path> packs;
  std::error_code ec;
  for (auto& e : fs::recursive_directory_iterator(cache / "objects" / "packs", ec))
    if (e.path().extension() == ".frp") packs.push_back(e.path());
  std::sort(packs.begin(), packs.end());
  std::vector<PackedFrame> out;
  for (const auto& p : packs)
    scan_pack(p, 0, [&](const PackedRecord& r) {
      const std::string& id = r.header.node_id;
      if (r.fault == EntryFault::None && (id == node_id || id.rfind(node_id + "@", 0) == 0)) out.push_back({r.header.key, r.at});
      return true;
    });
  return out;
}

// Flips one byte in the middle of a packed record's payload: its framing
// still reads, its checksum fails.
inline void damage_packed(const PackedEntry& at) {
  std::fstream io(at.file, std::ios::in | std::ios::out | std::ios::binary);
  const auto where = std::streamoff(at.offset + at.length - 8 - (at.length - 8) / 8);
  io.seekg(where);
  const char c = char(io.get());
  io.seekp(where);
  io.put(char(c ^ 0x5a));
}

class SilentReporter : public Reporter {
 public:
  std::vector<std::string> warnings;       // the run's own (cache, plan)
  std::vector<std::string> node_warnings;  // what nodes logged as warnings
  void message(bool warning, const std::string& m) override {
    if (warning) warnings.push_back(m);
  }
  void log(size_t, bool warning, const std::string& m) override {
    std::lock_guard<std::mutex> lock(mu_);  // nodes log from worker threads
    if (warning) node_warnings.push_back(m);
  }

 private:
  std::mutex mu_;
};

// Runs a graph in-process; keeps everything alive for inspection.
struct GraphRun {
  GraphDef graph;
  Plan plan;
  SilentReporter reporter;
  std::unique_ptr<DiskCache> cache;
  std::unique_ptr<Executor> exec;

  GraphRun(const fs::path& file, const fs::path& cache_dir, RunOptions opts = {}, std::vector<std::string> sets = {}) {
    LoadOptions lo;
    lo.sets = std::move(sets);
    graph = load_graph(file.string(), lo);
    plan = make_plan(graph);
    cache = std::make_unique<DiskCache>(cache_dir, [this](const std::string& m) { reporter.warnings.push_back(m); });
    exec = std::make_unique<Executor>(plan, *cache, opts, reporter);
    exec->run();
  }
  size_t count(NodeStatus s) const {
    size_t n = 0;
    for (auto& r : exec->results()) n += r.status == s;
    return n;
  }
  size_t index(const std::string& id) const {
    for (size_t i = 0; i < plan.nodes.size(); ++i)
      if (plan.nodes[i].id == id) return i;
    throw std::runtime_error("no plan node " + id);
  }
  NodeStatus status(const std::string& id) const { return exec->results()[index(id)].status; }
  ValuePtr value(const std::string& id, const std::string& port) { return exec->get(index(id), port); }
};

}  // namespace furrow::test

#define FURROW_SKIP_WITHOUT_LEARNING() \
  if (!::furrow::test::built_with_learning()) GTEST_SKIP() << "built without libtorch (-DFURROW_WITH_TORCH=OFF): no learning stages"

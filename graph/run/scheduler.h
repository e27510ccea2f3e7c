#pragma once
// Runs a Plan on oneTBB's flow graph: a continue_node per plan node, so
// independent nodes run concurrently; foreach nodes run their frames through
// a bounded parallel pipeline, results gathered in frame order. Every output
// goes to the cache; a node whose outputs are all cached is not run at all.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "graph/run/plan.h"
#include "graph/run/rank_processes.h"
#include "graph/run/timeline.h"
#include "graph/run/work_selection.h"
#include "graph/store/cache.h"

namespace furrow {

enum class NodeStatus { Pending, Running, Computed, Cached, Failed, Skipped };
const char* status_name(NodeStatus s);

struct NodeResult {
  NodeStatus status = NodeStatus::Pending;
  double seconds = 0;
  size_t frames = 0, frames_cached = 0;  // foreach nodes: frames this run took, of them reused
  size_t sequence_frames = 0;            // foreach nodes: the whole sequence's length
  bool partial = false;                  // only some chunks of frames were this run's (WorkSelection)
  std::string error;                     // failure or skip reason
  std::vector<std::string> ranks;        // a node with ranks: where each ran ("rank 1 on node7 (pid 4242)")
};

// Receives the run's events; the console implementation draws progress.
class Reporter {
 public:
  virtual ~Reporter() = default;
  virtual void started(size_t node) {}
  virtual void progress(size_t node, double done, double total, const std::string& msg) {}
  virtual void finished(size_t node, const NodeResult& r) {}
  virtual void log(size_t node, bool warning, const std::string& msg) {}
  virtual void message(bool warning, const std::string& msg) {}  // not tied to a node
};

struct RunOptions {
  int jobs = 2;
  bool keep_going = false;
  uint64_t mem_limit = 2ull << 30;
  size_t frames_in_flight = 0;              // 0: 2 x jobs
  const std::atomic<bool>* interrupt = nullptr;  // set by SIGINT
  // Compute only this part of the plan (nullptr: all of it); the rest stays
  // pending unless a selected node needs an output the cache lacks.
  const WorkSelection* only = nullptr;
  // How a node with ranks (NodeSpec::ranks_param above 1) starts its other
  // ranks: the command of one (`furrow rank` with the run's plugins; the task
  // file and --rank R are appended) and where it runs. Empty: such a node fails, saying so.
  std::vector<std::string> rank_command;
  RankLaunch rank_launch = RankLaunch::Local;
};

class Executor {
 public:
  Executor(const Plan& plan, const DiskCache& cache, RunOptions opts, Reporter& reporter);
  ~Executor();

  // Computes every node whose outputs are not cached. Returns when all nodes
  // are done, failed or skipped; never hangs on a failure.
  void run();
  // A node output's value (memory, disk, or recomputed if its entry went bad).
  ValuePtr get(size_t node, const std::string& port);

  const std::vector<NodeResult>& results() const { return results_; }
  // Sets a node's result before run() (it is then not run: a node that
  // another process failed, so that its dependents are skipped), or after
  // (what run.json says of a node that another process computed).
  void set_result(size_t node, NodeResult r) { results_.at(node) = std::move(r); }
  // A node failed, or one was skipped for a reason other than an interruption.
  bool failed() const;
  bool interrupted() const { return opts_.interrupt && opts_.interrupt->load(); }
  bool stopped() const { return stop_.load() || interrupted(); }
  const MemoryCache& memory() const { return mem_; }
  // When each node (and each run of a foreach node's frames) ran, and on which worker.
  const Timeline& timeline() const { return timeline_; }
  const DiskCache& cache() const { return cache_; }

 private:
  class Context;
  class FrameRun;  // one foreach node's frames (compute_frames)
  void run_node(size_t i);
  void compute_node(size_t i);  // caller holds the node's mutex
  void compute_once(size_t i, const std::map<std::string, ValuePtr>& inputs);
  // compute_once's call of a node with `ranks` processes (rank 0 here).
  void compute_ranked(size_t i, Context& ctx, int ranks);
  // Warns where a sequence that node i holds whole (PortSpec::holds_whole)
  // would not fit in --mem-limit.
  void check_whole_sequences(size_t i, const std::map<std::string, ValuePtr>& inputs);
  void compute_frames(size_t i, const std::map<std::string, ValuePtr>& inputs);
  bool outputs_cached(size_t i) const;
  void save_recipe(size_t i) const;
  void store_output(size_t i, const Key& key, const ValuePtr& v);

  const Plan& plan_;
  const DiskCache& cache_;
  RunOptions opts_;
  Reporter& reporter_;
  MemoryCache mem_;
  std::vector<NodeResult> results_;
  std::vector<std::unique_ptr<std::mutex>> locks_;
  std::atomic<bool> stop_{false};
  Timeline timeline_;
};

}  // namespace furrow

#pragma once
// A plan cut into cluster jobs, for an executor that hands work to a batch
// system (the Slurm executor; any array system through the same pieces).
// Pure: no batch system is asked anything here.
//
// Every node whose outputs are not all cached becomes work: a foreach node a
// job array whose tasks take chunks of frames (task t of T takes chunks t,
// t+T, ... of `frames_per_task` frames: see FrameChunks), any other node one
// job. A chain of plain nodes where each is the only pending consumer of the
// one before shares one job (their job overhead, seconds each on a busy
// cluster, dwarfs cheap nodes), unless their resources differ or a node
// computes in several processes (ranks). A job waits
// for the jobs of the pending nodes it reads (Slurm: --dependency=afterok).
//
//   auto jobs = split_into_jobs(plan, pending, facts_frames, SplitOptions{});
//   for (auto& j : jobs) submit(j);   // in order: a job's `after` come first
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "graph/load/graph_def.h"
#include "graph/run/plan.h"

namespace furrow {

struct JobSpec {
  std::string name;               // its first node's id
  std::vector<size_t> nodes;      // plan indices, upstream first
  size_t tasks = 0;               // an array of this many tasks; 0: a single job
  size_t frames_per_task = 0;     // an array's chunk size
  std::optional<size_t> frames;   // an array's frame count, where known before it runs
  std::vector<size_t> after;      // the jobs (indices into the list) this one waits for
  NodeResources resources;
  // Processes of the job's one node (its ranks param, NodeSpec::ranks_param):
  // Slurm runs that many tasks of it, each a rank. A node of several ranks
  // has a job to itself.
  int ranks = 1;
  bool array() const { return tasks > 0; }
};

struct SplitOptions {
  size_t frames_per_task = 8;
  size_t tasks_when_unknown = 4;  // an array whose frame count is known only once its inputs are
  size_t max_tasks = 1000;        // Slurm's MaxArraySize is 1001 by default
  bool group_chains = true;
};

// pending[i]: plan node i has to compute. frames[i]: a foreach node's frame
// count where known (static facts). Jobs come upstream first.
std::vector<JobSpec> split_into_jobs(const Plan& plan, const std::vector<bool>& pending,
                                     const std::vector<std::optional<size_t>>& frames, const SplitOptions& opts);

// Each foreach plan node's frame count where the graph alone says it
// (Node::infer over each variant: a seq.range's count, ...).
std::vector<std::optional<size_t>> static_frame_counts(const Plan& plan);

}  // namespace furrow

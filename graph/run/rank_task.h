#pragma once
// What a rank of a node with ranks (NodeSpec::ranks_param) needs to compute
// the node as rank 0 does, written by the engine into the attempt's folder
// and read by each `furrow rank` process: the node, its params, its inputs
// (as cache entries: a sequence of a million frames is its list of keys)
// and where the ranks meet.
//
//   write_rank_task(dir / "task.json", task);             // rank 0's engine
//   RankTask t = read_rank_task(dir / "task.json");       // furrow rank
#include <filesystem>
#include <map>
#include <string>

#include "graph/api/hash.h"
#include "graph/api/params.h"

namespace furrow {

struct RankTask {
  std::string node_type, node_id, plan_id;
  Key key;            // the node's: checkpoints live in its work folder
  uint64_t seed = 0;  // ComputeContext::seed, the same on every rank
  int jobs = 1;       // each rank's thread budget
  int ranks = 1;
  bool across_machines = false;       // RankInfo::across_machines
  std::filesystem::path cache_root;   // where the inputs are
  std::filesystem::path work_dir;     // the node's work folder (shared by the ranks)
  std::filesystem::path rendezvous;   // RankInfo::rendezvous
  std::map<std::string, Key> inputs;  // connected port -> its value's cache entry
  Params params;                      // every param, defaults filled in
};

// Atomic: a rank never reads half a task. Throws naming the file.
void write_rank_task(const std::filesystem::path& file, const RankTask& task);
// Throws naming the file and what is wrong in it.
RankTask read_rank_task(const std::filesystem::path& file);

}  // namespace furrow

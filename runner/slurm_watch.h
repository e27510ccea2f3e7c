#pragma once
// Follows a submission's jobs until every task has ended: squeue for queued
// and running, the result records `furrow job` writes for how each ended
// (Slurm's accounting may be off, as on the local cluster), and Slurm's
// final state for a task that ended without one (killed, cancelled, out of
// memory or time). Shows progress through the run's Reporter, frames by
// counting the frame entries that have reached the cache.
#include <atomic>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graph/store/cache.h"
#include "graph/run/plan.h"
#include "graph/run/scheduler.h"
#include "runner/cluster_records.h"
#include "runner/slurm_client.h"

namespace furrow::cli {

enum class TaskState { Queued, Running, Done, Failed, Cancelled };

struct TaskView {
  std::string id;  // "123" or "123_4"
  TaskState state = TaskState::Queued;
  std::string host, slurm_state, why;
  std::optional<TaskRecord> record;
  int unaccounted = 0;  // polls it has been neither listed nor recorded
  bool listed_active = false;  // the last squeue listed it queued or running
  bool final() const { return state == TaskState::Done || state == TaskState::Failed || state == TaskState::Cancelled; }
};

struct JobView {
  SubmittedJob job;
  std::vector<TaskView> tasks;
  std::string cancelled_why;  // set when this run cancelled it
  // Whether Slurm still has any of its tasks queued or running (as of the last refresh).
  bool active() const {
    for (auto& t : tasks)
      if (t.listed_active) return true;
    return false;
  }
  bool final() const {
    for (auto& t : tasks)
      if (!t.final()) return false;
    return true;
  }
};

// One look at every task of `jobs` (squeue once, then the records).
void refresh(std::vector<JobView>& jobs, const SlurmClient& slurm, const std::filesystem::path& run_dir);

std::vector<JobView> views_of(const Submission& s);
const char* state_name(TaskState s);

struct WatchOptions {
  bool keep_going = false;
  double poll_seconds = 2;
};

// Waits for every job; a failure cancels the rest (or, keep_going, only
// what waits on it). Returns false when interrupted (having cancelled
// every job it was following).
bool watch_jobs(std::vector<JobView>& jobs, const Plan& plan, const DiskCache& cache, const SlurmClient& slurm,
                const std::filesystem::path& run_dir, Reporter& reporter, const WatchOptions& opts,
                const std::atomic<bool>& interrupted);

// What the jobs did to each plan node they ran: by plan index, the result
// run.json and the summary show, and the node's Slurm fields for run.json.
struct ClusterOutcome {
  std::map<size_t, NodeResult> results;
  std::map<std::string, nlohmann::ordered_json> extras;  // by node id
};
ClusterOutcome outcome_of(const std::vector<JobView>& jobs, const Plan& plan, const std::filesystem::path& run_dir);

}  // namespace furrow::cli

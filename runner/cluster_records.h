#pragma once
// What the processes of one cluster run tell each other through the run
// folder, which (like the cache) lives on a filesystem every node sees:
//
//   DIR/slurm/submission.json   the jobs submitted: id, nodes, tasks, waits
//   DIR/slurm/jobs/<name>.sh    each job's script (what sbatch ran)
//   DIR/slurm/logs/<name>_<id>.out   each job's (or task's) stdout and stderr
//   DIR/slurm/results/<id>.json     what a job or task did, written by
//                                   `furrow job` as its last act
//
// Records are written whole (temporary file, then rename), so a reader sees
// none or all of one. Nothing here needs a lock.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace furrow::cli {

struct NodeOutcome {
  std::string id;
  std::string status;   // computed | cached | failed | skipped | interrupted | pending
  double seconds = 0;
  size_t frames = 0, frames_reused = 0, sequence_frames = 0;
  bool partial = false;
  std::string error;
  // A node with ranks: where each ran, "rank 1 on node7 (pid 4242)".
  std::vector<std::string> ranks;
};

// One job's or array task's result record.
struct TaskRecord {
  std::string job;      // "123" or "123_4"
  std::string host;
  double seconds = 0;
  std::string status;   // ok | failed | interrupted
  std::vector<NodeOutcome> nodes;
};

struct SubmittedJob {
  std::string name;
  std::string id;                     // Slurm's job id
  std::vector<std::string> nodes;     // plan node ids, in the order the job computes them
  std::vector<std::string> keys;      // their cache keys (a job refuses a graph that changed)
  size_t tasks = 0;                   // 0: not an array
  size_t frames_per_task = 0;
  std::optional<size_t> frames;
  std::vector<std::string> after;     // job ids it waits for
  std::string log;                    // log file pattern as given to sbatch
};

struct Submission {
  std::string graph, graph_hash, cache, submitted;
  std::vector<std::string> sets, plugins;
  std::vector<SubmittedJob> jobs;
};

std::filesystem::path slurm_dir(const std::filesystem::path& run_dir);
std::filesystem::path results_dir(const std::filesystem::path& run_dir);

void write_task_record(const std::filesystem::path& dir, const TaskRecord& r);
std::optional<TaskRecord> read_task_record(const std::filesystem::path& file);

void write_submission(const std::filesystem::path& run_dir, const Submission& s);
// nullopt when there is none; throws naming the file when it is unreadable.
std::optional<Submission> read_submission(const std::filesystem::path& run_dir);

// The ids a job's tasks are known by: "123" for a job, "123_0".."123_{n-1}" for an array.
std::vector<std::string> task_ids(const SubmittedJob& j);

// The last `lines` lines of a text file ("" when it cannot be read).
std::string tail_of(const std::filesystem::path& file, size_t lines);

}  // namespace furrow::cli

#pragma once
// Shared pieces of the furrow command line.
#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace furrow::cli {

enum Exit { kOk = 0, kNodeFailed = 1, kUsage = 2, kInterrupted = 130 };

struct Common {
  std::vector<std::string> plugins;
  std::string cache;
  std::vector<std::string> sets;
};

struct RunArgs {
  std::string graph, out;
  int jobs = 2;
  bool keep_going = false, quiet = false;
  std::string mem_limit = "2G";
  size_t frames_in_flight = 0;
  // Where the work runs: "local" (this process's threads) or "slurm".
  std::string executor = "local";
  std::vector<std::string> slurm_args;  // passed to every sbatch (--slurm-arg=--partition=gpu)
  size_t frames_per_task = 8;           // a foreach array task's chunk of frames (slurm, --shard)
  bool detach = false;                  // slurm: return once submitted
  std::string shard;                    // "I/N": compute the I-th of N parts, export nothing
  double poll_seconds = 2;              // slurm: how often squeue is asked
};

// `furrow job`: what one Slurm job (or array task) runs; internal.
struct JobArgs {
  std::string graph;
  std::vector<std::string> nodes, keys;  // plan node ids and the keys they were submitted with
  size_t frames_per_task = 0, tasks = 0;  // an array task's chunks (FrameChunks); 0: whole nodes
  long task = -1;                         // this task; -1: $SLURM_ARRAY_TASK_ID
  std::string record_dir;                 // where the result record goes
  int jobs = 1;
};

// Loads built-in nodes and plugins; prints the error and returns false on failure.
bool load_nodes(const Common& c);

int cmd_run(const Common& c, const RunArgs& a);
// --executor slurm, and a local run into a folder whose submission still runs.
int cmd_run_slurm(const Common& c, const RunArgs& a);
int cmd_job(const Common& c, const JobArgs& a);
// Whether run folder `run_dir` has a Slurm submission with jobs still queued or running.
bool has_running_submission(const std::filesystem::path& run_dir);
int cmd_status(const Common& c, const std::string& run_dir);
// `furrow rank TASK --rank R`: one of a node's other ranks (runner/rank_command.cpp).
struct RankArgs {
  std::string task;
  int rank = -1;  // -1: $SLURM_PROCID + rank_offset
  int rank_offset = 0;
};
int cmd_rank(const Common& c, const RankArgs& a);
// The command that starts one rank (this executable's `rank`, the run's plugins): RunOptions::rank_command.
std::vector<std::string> rank_command(const Common& c);
// `furrow report DIR`: rewrites DIR/index.html (runner/report/report.h).
int cmd_report(const Common& c, const std::string& run_dir);
// `furrow pick MESH`: writes the landmark picking page (runner/report/pick_page.h).
struct PickArgs {
  std::string mesh, out, landmarks;
};
int cmd_pick(const PickArgs& a);
// `furrow diff A B`: two run folders compared (runner/diff/).
struct DiffArgs {
  std::string a, b, out;
  bool all_metrics = false;
};
int cmd_diff(const DiffArgs& a);
// Writes the run page after a run; says where, or why not (never fails the run).
void write_run_page(const Common& c, const std::filesystem::path& run_dir);
int cmd_validate(const Common& c, const std::string& graph);
int cmd_explain(const Common& c, const std::string& graph, bool keys = false);
int cmd_dot(const Common& c, const std::string& graph);
int cmd_nodes(const Common& c);
int cmd_describe(const Common& c, const std::string& type);
int cmd_cache(const Common& c, const std::string& action, const std::string& max_size, const std::string& group);

extern std::atomic<bool> g_interrupted;
void install_interrupt_handler();

}  // namespace furrow::cli

#pragma once
// Ranks 1 .. N-1 of one compute of a node with ranks: started as child
// processes of this one (each `command TASK --rank R`, its output in
// FOLDER/rank_R.log) or as one `srun` step inside a Slurm job (each task a
// rank), watched by the pids started here, and named when one fails.
//
//   RankProcesses others(command, RankLaunch::Local, folder, task_file, 2, 1);
//   try { compute rank 0 here; } catch (...) { throw std::runtime_error(others.failure(e)); }
//   others.wait();   // throws naming a rank that failed
#include <filesystem>
#include <functional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace furrow {

enum class RankLaunch {
  Local,  // child processes here
  Srun,   // srun inside the Slurm job this process runs in: Slurm places them
};

class RankProcesses {
 public:
  // Starts ranks 1 .. ranks - 1 (`threads` CPUs each under srun); throws
  // when one cannot start.
  RankProcesses(const std::vector<std::string>& command, RankLaunch launch, const std::filesystem::path& folder,
                const std::filesystem::path& task_file, int ranks, int threads);
  // Stops (by the pids started here) whatever still runs.
  ~RankProcesses();
  RankProcesses(const RankProcesses&) = delete;
  RankProcesses& operator=(const RankProcesses&) = delete;

  // Waits until every other rank has written its placement (rank_R.json:
  // started, its node made and its inputs read), so that rank 0 never waits
  // at the rendezvous for a rank that is gone; throws naming one that ended
  // first, or that did not start within `timeout_seconds`; returns early
  // (false) when `stop` says so (an interrupted run).
  bool wait_started(const std::filesystem::path& folder, int ranks, double timeout_seconds, const std::function<bool()>& stop);
  // After rank 0 computed: waits for every other rank; throws naming each
  // that failed, how, and its log.
  void wait();
  // Rank 0 failed with `what`: the message to fail the node with. When
  // another rank died first (the usual cause: rank 0's all-reduce lost its
  // peer), it names that rank; the rest are stopped.
  std::string failure(const std::string& what);

 private:
  struct Child {
    pid_t pid = -1;
    std::string name;  // "rank 1", or "ranks 1-3 (srun)"
    std::filesystem::path log;
    int status = 0;
    bool done = false;
  };
  // Child i's status without blocking (or blocking); true once it ended.
  bool reap(Child& c, bool block);
  // How child c ended, in words; "" when it exited 0.
  static std::string ending(const Child& c);
  void stop_all();
  std::vector<Child> children_;
};

// A short account of each rank this attempt's folder knows of (the files
// ranks write as they start: rank, host, pid), "rank 1 on node7 (pid 4242)".
std::vector<std::string> rank_placements(const std::filesystem::path& folder);

}  // namespace furrow

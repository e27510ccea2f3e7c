// furrow rank: one of the other ranks of a node that computes in several
// processes (NodeSpec::ranks_param), started by the engine of the run that
// computes the node (or by srun in its Slurm job). Users never type it.
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <unistd.h>

#include "base/io/this_process.h"
#include "graph/run/rank_task.h"
#include "graph/run/rank_worker.h"
#include "runner/cli.h"

namespace furrow::cli {

std::vector<std::string> rank_command(const Common& c) {
  const std::filesystem::path exe = this_executable();
  std::vector<std::string> argv{exe.empty() ? std::string("furrow") : exe.string(), "rank"};
  for (auto& p : c.plugins) argv.insert(argv.end(), {"--plugin", std::filesystem::absolute(p).string()});
  return argv;
}

int cmd_rank(const Common& c, const RankArgs& a) {
  int rank = a.rank;
  if (rank < 0) {  // srun's task: its $SLURM_PROCID after the offset
    const char* id = std::getenv("SLURM_PROCID");
    if (!id) {
      std::fprintf(stderr, "furrow rank: give --rank, or run it under srun ($SLURM_PROCID) with --rank-offset\n");
      return kUsage;
    }
    rank = a.rank_offset + std::atoi(id);
  }
  const std::filesystem::path folder = std::filesystem::path(a.task).parent_path();
  // Its own log beside the task's, whoever started it (srun's output is one file for all).
  if (a.rank < 0 && !std::freopen((folder / fmt::format("rank_{}.log", rank)).c_str(), "a", stderr))
    std::fprintf(stdout, "furrow rank %d: cannot open its log in %s\n", rank, folder.c_str());
  try {
    const RankTask t = read_rank_task(a.task);
    if (!load_nodes(c)) return kUsage;
    compute_rank(
        t, rank,
        [](const std::string& line) {
          std::fputs(line.c_str(), stderr);
          std::fflush(stderr);
        },
        [&] { write_rank_placement(folder, rank); });
    return kOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow rank %d: %s\n", rank, e.what());
    return kNodeFailed;
  }
}

}  // namespace furrow::cli

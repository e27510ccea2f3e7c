#pragma once
// One rank (1 .. ranks - 1) of a node with ranks, in its own process (what
// `furrow rank` runs): the node made from the registry, its params and
// inputs the task's (inputs read from the cache), compute() called with the
// rank's RankInfo; what it outputs is let go (rank 0 sets the outputs). Its
// log lines and progress go to `log`. Throws what the node threw.
//
//   RankTask t = read_rank_task(dir / "task.json");
//   compute_rank(t, 1, [](const std::string& line) { std::fputs(line.c_str(), stderr); },
//                [&] { write_rank_placement(dir, 1); });
#include <functional>
#include <string>

#include "graph/run/rank_task.h"

namespace furrow {

// `started` is called once the node is made and its inputs are read (the
// rank then writes its placement: write_rank_placement).
void compute_rank(const RankTask& task, int rank, const std::function<void(const std::string& line)>& log,
                  const std::function<void()>& started);

// The file rank `rank` writes into the attempt's folder as it starts (its
// host and pid: rank_placements reads them), atomically.
void write_rank_placement(const std::filesystem::path& folder, int rank);

}  // namespace furrow

#pragma once
// Runs a program with an argument vector (no shell, so no quoting to get
// wrong) and gives its exit status and what it printed: how the Slurm
// executor calls sbatch, squeue, scancel and scontrol.
#include <string>
#include <vector>

namespace furrow::cli {

struct ProcessResult {
  int code = -1;      // exit status; -1 when it could not start or died of a signal
  std::string out;    // stdout
  std::string err;    // stderr (or why it could not start)
};

// argv[0] is looked up in PATH.
ProcessResult run_process(const std::vector<std::string>& argv);

// Whether `program` is on PATH.
bool on_path(const std::string& program);

}  // namespace furrow::cli

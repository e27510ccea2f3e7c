#pragma once
// The few Slurm commands the executor needs, called as programs (sbatch,
// squeue, scancel, scontrol: what every Slurm user has; no libslurm ABI to
// match). SLURM_CONF in the environment picks the cluster, as for any
// Slurm command (scripts/local-slurm.sh prints it for the local one).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace furrow::cli {

// One job, or one task of an array ("123", "123_4"), as squeue lists it.
struct SlurmTask {
  std::string state;   // PENDING, RUNNING, COMPLETING, ...
  std::string host;    // where it runs ("" while pending)
  std::string reason;  // why it is pending (Dependency, Resources, ...)
};

class SlurmClient {
 public:
  // Whether sbatch, squeue and scancel are on PATH.
  static bool available();
  // Submits `script` with `args` (sbatch options) and gives the job id.
  // Throws std::runtime_error with sbatch's message when it refuses.
  std::string submit(const std::vector<std::string>& args, const std::filesystem::path& script) const;
  // The jobs of `ids` (array jobs as their tasks, pending ones included)
  // that the controller still lists as queued or running.
  std::map<std::string, SlurmTask> queue(const std::vector<std::string>& ids) const;
  // scancel of exactly these ids (jobs, arrays or "123_4" tasks); quiet
  // about ids that have ended.
  void cancel(const std::vector<std::string>& ids) const;
  // A finished job's state as the controller still remembers it
  // (COMPLETED, FAILED, CANCELLED, TIMEOUT, OUT_OF_MEMORY, ...), if it does.
  std::optional<std::string> final_state(const std::string& id) const;
};

}  // namespace furrow::cli

#pragma once
// Turns a plan's jobs (graph/run/job_split.h) into Slurm jobs: one script per
// job under DIR/slurm/jobs/ that runs `furrow job` on the same graph, --set
// and plugins, and one sbatch each, upstream first, each waiting for its
// inputs' jobs (--dependency=afterok, --kill-on-invalid-dep=yes).
#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "graph/run/job_split.h"
#include "graph/run/plan.h"
#include "runner/cli.h"
#include "runner/cluster_records.h"
#include "runner/slurm_client.h"

namespace furrow::cli {

struct SubmitContext {
  const Plan& plan;
  const Common& common;
  const RunArgs& args;
  std::filesystem::path furrow_exe, graph, cache, run_dir, cwd;
};

// Submits `jobs` and gives the record of what was submitted (also written
// to DIR/slurm/submission.json after every sbatch, so that a crash or a
// Ctrl-C part-way still knows what to cancel). On an sbatch refusal or an
// interruption it cancels what it submitted and throws.
Submission submit_jobs(const SubmitContext& ctx, const std::vector<JobSpec>& jobs, const SlurmClient& slurm,
                       const std::atomic<bool>& interrupted);

// `s` in single quotes for sh.
std::string shell_quote(const std::string& s);

}  // namespace furrow::cli

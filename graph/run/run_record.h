#pragma once
// Exports a run's outputs into the run folder and writes its record:
// run.json (graph, vars, params, versions, per-node status), metrics.json
// (every exported metrics output, merged) and a provenance file beside each
// exported file.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graph/run/scheduler.h"

namespace furrow {

struct RunInfo {
  std::string run_id;
  std::filesystem::path out_dir;
  std::vector<std::string> sets;
  int jobs = 1;
  double seconds = 0;
  std::string started;  // ISO-8601
  std::string executor = "local";  // or "slurm"
  // Per plan node id, fields merged into its run.json record (the Slurm
  // executor's job ids, hosts and seconds; the tail of a failed job's log).
  std::map<std::string, nlohmann::ordered_json> node_extras;
};

// The process's peak resident memory so far, and the in-memory value
// layer's peak against its budget (--mem-limit): what a long sequence costs.
// run.json's `memory`, and the line that ends a run.
struct MemoryUse {
  uint64_t peak_rss_bytes = 0, layer_peak_bytes = 0, layer_limit_bytes = 0;
};
MemoryUse memory_use(const Executor& ex);

// Exports every output whose node succeeded; returns false if any export failed.
bool export_and_record(const Plan& plan, Executor& ex, const RunInfo& info, Reporter& reporter);

// Furrow's version and git revision, for records and --version.
std::string furrow_version();
std::string furrow_git_revision();

}  // namespace furrow

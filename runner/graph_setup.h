#pragma once
// Loading a graph and its plan for the commands that run one (run, job,
// validate, explain, dot): every diagnostic printed with its file:line.
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "graph/load/graph_def.h"
#include "graph/run/plan.h"
#include "graph/run/run_record.h"
#include "graph/run/scheduler.h"
#include "runner/cli.h"

namespace furrow::cli {

// Loads nodes, plugins and the graph, and validates it; prints every
// diagnostic and gives nullopt on error.
std::optional<GraphDef> load_checked_graph(const Common& c, const std::string& file);
// The plan, or nullopt after printing what stops it (an input path param
// that cannot be hashed: unreadable, a system file, a huge folder).
std::optional<Plan> plan_of(const GraphDef& g, const std::string& file);
// The end of a run: its id and seconds into `info`, the exports, run.json
// and metrics.json (export_and_record), then the reporter closed and the
// summary table printed. False when an export or the record failed.
bool export_and_summarize(const Plan& plan, Executor& ex, RunInfo& info, std::unique_ptr<Reporter>& reporter,
                          std::chrono::steady_clock::time_point t0);
// Now, as 2026-12-19T09:30:00Z.
std::string iso_now();

}  // namespace furrow::cli

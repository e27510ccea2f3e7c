// Loading a graph and its plan for the commands that run one.
#include "runner/graph_setup.h"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <unistd.h>

#include "graph/api/hash.h"
#include "graph/run/progress.h"

namespace furrow::cli {

static void print_graph_error(const GraphError& e, const std::string& file) {
  std::fputs(e.what(), stderr);
  std::fprintf(stderr, "furrow: %zu error%s in %s\n", e.diags.items().size(), e.diags.items().size() == 1 ? "" : "s", file.c_str());
}

// Loads and validates; prints every diagnostic and returns nullopt on error.
std::optional<GraphDef> load_checked_graph(const Common& c, const std::string& file) {
  if (!load_nodes(c)) return std::nullopt;
  try {
    LoadOptions opts;
    opts.sets = c.sets;
    return load_graph(file, opts);
  } catch (const GraphError& e) {
    print_graph_error(e, file);
    return std::nullopt;
  }
}

// The plan, or nullopt after printing what stops it (an input path param
// that cannot be hashed: unreadable, a system file, a huge folder).
std::optional<Plan> plan_of(const GraphDef& g, const std::string& file) {
  try {
    return make_plan(g);
  } catch (const GraphError& e) {
    print_graph_error(e, file);
    return std::nullopt;
  }
}

std::string iso_now() {
  auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", tm);
}

// One line: the peak resident memory and what the in-memory layer held.
static std::string memory_summary(const Executor& ex) {
  const MemoryUse m = memory_use(ex);
  return fmt::format("memory: peak {} resident; in-memory values at most {} of --mem-limit {}\n", format_size(m.peak_rss_bytes),
                     format_size(m.layer_peak_bytes), format_size(m.layer_limit_bytes));
}

bool export_and_summarize(const Plan& plan, Executor& ex, RunInfo& info, std::unique_ptr<Reporter>& reporter,
                          std::chrono::steady_clock::time_point t0) {
  Hasher h;
  h.add(info.started).add(plan.graph->file_hash).add(uint64_t(::getpid()));
  info.run_id = h.digest().short_hex();
  bool exported = true;
  try {
    // Also after an interruption: run.json records the statuses and the
    // outputs of finished nodes still export.
    info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    exported = export_and_record(plan, ex, info, *reporter);
  } catch (const std::exception& e) {
    reporter->message(true, fmt::format("writing the run folder failed: {}", e.what()));
    exported = false;
  }
  reporter.reset();
  std::fputs(("\n" + summary_table(plan, ex.results())).c_str(), stderr);
  std::fputs(memory_summary(ex).c_str(), stderr);
  std::fprintf(stderr, "run folder: %s\n", info.out_dir.c_str());
  return exported;
}

}  // namespace furrow::cli

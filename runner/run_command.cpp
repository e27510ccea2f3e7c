// furrow run / validate / explain / dot.
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "graph/cache.h"
#include "graph/explain.h"
#include "graph/graph_def.h"
#include "graph/plan.h"
#include "graph/progress.h"
#include "graph/run_record.h"
#include "graph/scheduler.h"
#include "runner/cli.h"

namespace fs = std::filesystem;

namespace furrow::cli {

namespace {
void print_graph_error(const GraphError& e, const std::string& file) {
  std::fputs(e.what(), stderr);
  std::fprintf(stderr, "furrow: %zu error%s in %s\n", e.diags.items().size(), e.diags.items().size() == 1 ? "" : "s", file.c_str());
}

// Loads and validates; prints every diagnostic and returns nullopt on error.
std::optional<GraphDef> load(const Common& c, const std::string& file) {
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
}  // namespace

int cmd_validate(const Common& c, const std::string& graph) {
  auto g = load(c, graph);
  if (!g) return kUsage;
  auto planned = plan_of(*g, graph);
  if (!planned) return kUsage;
  Plan& plan = *planned;
  std::printf("%s: ok (%zu variant%s, %zu plan nodes)\n", graph.c_str(), g->variants.size(),
              g->variants.size() == 1 ? "" : "s", plan.nodes.size());
  return kOk;
}

int cmd_explain(const Common& c, const std::string& graph, bool keys) {
  auto g = load(c, graph);
  if (!g) return kUsage;
  auto planned = plan_of(*g, graph);
  if (!planned) return kUsage;
  Plan& plan = *planned;
  DiskCache cache(default_cache_root(c.cache), [](const std::string& m) { std::fprintf(stderr, "warning: %s\n", m.c_str()); });
  auto ex = explain(plan, cache);
  size_t w = 4, recompute = 0;
  for (auto& n : plan.nodes) w = std::max(w, n.id.size());
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    if (keys) std::printf("%s  ", plan.nodes[i].key.hex().c_str());
    std::printf("%-*s  %-9s  %s\n", int(w), plan.nodes[i].id.c_str(), ex[i].cached ? "cached" : "recompute",
                ex[i].reason.c_str());
    recompute += !ex[i].cached;
  }
  std::printf("%zu of %zu nodes would compute\n", recompute, plan.nodes.size());
  return kOk;
}

int cmd_dot(const Common& c, const std::string& graph) {
  auto g = load(c, graph);
  if (!g) return kUsage;
  auto planned = plan_of(*g, graph);
  if (!planned) return kUsage;
  Plan& plan = *planned;
  DiskCache cache(default_cache_root(c.cache));
  std::fputs(to_dot(plan, explain(plan, cache)).c_str(), stdout);
  return kOk;
}

int cmd_run(const Common& c, const RunArgs& a) {
  install_interrupt_handler();
  auto t0 = std::chrono::steady_clock::now();
  std::string started = iso_now();
  auto g = load(c, a.graph);
  if (!g) return kUsage;
  auto planned = plan_of(*g, a.graph);
  if (!planned) return kUsage;
  Plan& plan = *planned;
  RunOptions opts;
  opts.jobs = a.jobs;
  opts.keep_going = a.keep_going;
  opts.frames_in_flight = a.frames_in_flight;
  opts.interrupt = &g_interrupted;
  try {
    opts.mem_limit = parse_size(a.mem_limit);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow: --mem-limit: %s\n", e.what());
    return kUsage;
  }
  auto reporter = make_console_reporter(plan, isatty(STDERR_FILENO), a.quiet);
  DiskCache cache(default_cache_root(c.cache), [&](const std::string& m) { reporter->message(true, m); });
  Executor ex(plan, cache, opts, *reporter);
  ex.run();

  RunInfo info;
  info.out_dir = a.out.empty() ? fs::path("out") / fs::path(a.graph).stem() : fs::path(a.out);
  info.sets = c.sets;
  info.jobs = a.jobs;
  info.started = started;
  Hasher h;
  h.add(started).add(plan.graph->file_hash).add(uint64_t(::getpid()));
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
  std::fprintf(stderr, "run folder: %s\n", info.out_dir.c_str());
  if (ex.interrupted()) return kInterrupted;
  if (ex.failed() || !exported) return kNodeFailed;
  return kOk;
}

}  // namespace furrow::cli

// furrow run / validate / explain / dot.
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "graph/store/cache.h"
#include "graph/run/explain.h"
#include "graph/load/graph_def.h"
#include "graph/run/plan.h"
#include "graph/run/progress.h"
#include "graph/run/run_record.h"
#include "graph/run/scheduler.h"
#include "graph/run/shard.h"
#include "runner/cli.h"
#include "runner/graph_setup.h"

namespace fs = std::filesystem;

namespace furrow::cli {


int cmd_validate(const Common& c, const std::string& graph) {
  auto g = load_checked_graph(c, graph);
  if (!g) return kUsage;
  auto planned = plan_of(*g, graph);
  if (!planned) return kUsage;
  Plan& plan = *planned;
  std::printf("%s: ok (%zu variant%s, %zu plan nodes)\n", graph.c_str(), g->variants.size(),
              g->variants.size() == 1 ? "" : "s", plan.nodes.size());
  return kOk;
}

int cmd_explain(const Common& c, const std::string& graph, bool keys) {
  auto g = load_checked_graph(c, graph);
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
  auto g = load_checked_graph(c, graph);
  if (!g) return kUsage;
  auto planned = plan_of(*g, graph);
  if (!planned) return kUsage;
  Plan& plan = *planned;
  DiskCache cache(default_cache_root(c.cache));
  std::fputs(to_dot(plan, explain(plan, cache)).c_str(), stdout);
  return kOk;
}

namespace {
// "I/N" -> {I, N}; nullopt (after saying why) when it is not one.
std::optional<std::pair<size_t, size_t>> parse_shard(const std::string& s) {
  size_t i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%zu%c%zu%c", &i, &slash, &n, &extra) != 3 || slash != '/' || n == 0 || i >= n || n > 100000) {
    std::fprintf(stderr, "furrow: --shard '%s': expected I/N with 0 <= I < N (e.g. 0/4 ... 3/4)\n", s.c_str());
    return std::nullopt;
  }
  return std::pair{i, n};
}
}  // namespace

int cmd_run(const Common& c, const RunArgs& a) {
  if (a.executor == "slurm") return cmd_run_slurm(c, a);
  install_interrupt_handler();
  auto t0 = std::chrono::steady_clock::now();
  std::string started = iso_now();
  auto g = load_checked_graph(c, a.graph);
  if (!g) return kUsage;
  auto planned = plan_of(*g, a.graph);
  if (!planned) return kUsage;
  Plan& plan = *planned;
  RunOptions opts;
  opts.jobs = a.jobs;
  opts.keep_going = a.keep_going;
  opts.frames_in_flight = a.frames_in_flight;
  opts.interrupt = &g_interrupted;
  opts.rank_command = rank_command(c);
  try {
    opts.mem_limit = parse_size(a.mem_limit);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow: --mem-limit: %s\n", e.what());
    return kUsage;
  }
  const fs::path out_dir = a.out.empty() ? fs::path("out") / fs::path(a.graph).stem() : fs::path(a.out);
  // A Slurm submission into this folder still running: follow it, then
  // export (computing here what it computes would do the work twice).
  if (a.shard.empty() && has_running_submission(out_dir)) return cmd_run_slurm(c, a);

  auto reporter = make_console_reporter(plan, isatty(STDERR_FILENO), a.quiet);
  DiskCache cache(default_cache_root(c.cache), [&](const std::string& m) { reporter->message(true, m); });
  cache.take_lease();  // what this run uses stays through a gc or clear in another shell
  std::optional<WorkSelection> shard;
  if (!a.shard.empty()) {
    auto part = parse_shard(a.shard);
    if (!part) return kUsage;
    std::vector<bool> pending(plan.nodes.size());
    for (size_t i = 0; i < plan.nodes.size(); ++i)
      for (auto& [_, k] : plan.nodes[i].out_keys) pending[i] = pending[i] || !cache.contains(k);
    shard = shard_selection(plan, pending, part->first, part->second, a.frames_per_task);
    opts.only = &*shard;
  }
  Executor ex(plan, cache, opts, *reporter);
  ex.run();
  if (shard) {
    // A shard exports nothing: the run that gathers (without --shard) does.
    reporter.reset();
    std::fputs(("\n" + summary_table(plan, ex.results())).c_str(), stderr);
    std::fprintf(stderr, "shard %s: done; `furrow run %s` without --shard (same --set and --cache) gathers and exports\n",
                 a.shard.c_str(), a.graph.c_str());
    if (ex.interrupted()) return kInterrupted;
    return ex.failed() ? kNodeFailed : kOk;
  }

  RunInfo info;
  info.out_dir = out_dir;
  info.sets = c.sets;
  info.jobs = a.jobs;
  info.started = started;
  const bool exported = export_and_summarize(plan, ex, info, reporter, t0);
  write_run_page(c, info.out_dir);
  if (ex.interrupted()) return kInterrupted;
  if (ex.failed() || !exported) return kNodeFailed;
  return kOk;
}

}  // namespace furrow::cli

// furrow run --executor slurm: the plan becomes Slurm jobs (slurm_submit),
// this process follows them (slurm_watch), then gathers and exports from
// the shared cache exactly as a local run does (run.json, metrics.json,
// the exported files), run.json adding each node's job ids, hosts and
// seconds. A run folder whose submission still runs is attached to, not
// submitted again.
#include <chrono>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

#include "base/io/this_process.h"
#include "graph/run/job_split.h"
#include "graph/run/progress.h"
#include "graph/run/run_record.h"
#include "graph/run/scheduler.h"
#include "graph/store/cache.h"
#include "runner/cli.h"
#include "runner/graph_setup.h"
#include "runner/slurm_submit.h"
#include "runner/slurm_watch.h"

namespace fs = std::filesystem;

namespace furrow::cli {

namespace {
fs::path furrow_executable() {
  const fs::path exe = this_executable();
  if (exe.empty()) throw std::runtime_error("cannot find the furrow executable (/proc/self/exe)");
  return exe;
}

// A submission into this folder whose jobs are still queued or running, and
// that is this plan's work: nullopt where there is none.
std::optional<Submission> running_submission(const fs::path& run_dir, const Plan& plan, const SlurmClient& slurm) {
  auto sub = read_submission(run_dir);
  if (!sub || sub->jobs.empty()) return std::nullopt;
  std::vector<JobView> views = views_of(*sub);
  refresh(views, slurm, run_dir);
  bool active = false;
  for (auto& v : views) active = active || v.active();
  if (!active) return std::nullopt;
  std::map<std::string, std::string> keys;
  for (auto& n : plan.nodes) keys[n.id] = n.key.hex();
  for (auto& j : sub->jobs)
    for (size_t k = 0; k < j.nodes.size(); ++k)
      if (!keys.count(j.nodes[k]) || (k < j.keys.size() && keys[j.nodes[k]] != j.keys[k])) {
        std::vector<std::string> ids;
        for (auto& x : sub->jobs) ids.push_back(x.id);
        throw std::runtime_error(fmt::format("{} has a Slurm submission of other work still running (node '{}' differs; jobs {}): "
                                             "wait for it (furrow status {}), cancel it (scancel {}) or run into another --out",
                                             run_dir.string(), j.nodes[k], fmt::join(ids, " "), run_dir.string(), fmt::join(ids, " ")));
      }
  return sub;
}
}  // namespace

bool has_running_submission(const fs::path& run_dir) {
  if (!fs::exists(slurm_dir(run_dir) / "submission.json") || !SlurmClient::available()) return false;
  try {
    auto sub = read_submission(run_dir);
    if (!sub) return false;
    std::vector<JobView> views = views_of(*sub);
    refresh(views, SlurmClient{}, run_dir);
    for (auto& v : views)
      if (v.active()) return true;
  } catch (const std::exception&) {
    return false;  // the slurm path says what is wrong with it, where it is asked to follow it
  }
  return false;
}

namespace {

constexpr int kGoOn = -1;  // not an exit status: the run goes on

// The submission the run follows: one still running into this folder for
// this plan (attached to), or the pending nodes submitted now (none when
// every node is cached). Returns kGoOn, or the exit status of a failure.
int submit_or_attach(const Common& c, const RunArgs& a, const Plan& plan, const DiskCache& cache, const fs::path& out_dir,
                     const SlurmClient& slurm, std::unique_ptr<Reporter>& reporter, std::optional<Submission>& sub) {
  try {
    sub = running_submission(out_dir, plan, slurm);
  } catch (const std::exception& e) {
    reporter.reset();
    std::fprintf(stderr, "furrow: %s\n", e.what());
    return kUsage;
  }
  if (sub) {
    reporter->message(false, fmt::format("{}: attaching to the submission of {} ({} jobs still to finish)", out_dir.string(),
                                         sub->submitted, sub->jobs.size()));
    return kGoOn;
  }
  std::vector<bool> pending(plan.nodes.size());
  for (size_t i = 0; i < plan.nodes.size(); ++i)
    for (auto& [_, k] : plan.nodes[i].out_keys) pending[i] = pending[i] || !cache.contains(k);
  SplitOptions so;
  so.frames_per_task = a.frames_per_task;
  const auto jobs = split_into_jobs(plan, pending, static_frame_counts(plan), so);
  if (jobs.empty()) {
    reporter->message(false, "every node is cached: nothing to submit");
    return kGoOn;
  }
  SubmitContext ctx{plan, c, a, furrow_executable(), fs::absolute(a.graph), cache.root(), out_dir, fs::current_path()};
  try {
    sub = submit_jobs(ctx, jobs, slurm, g_interrupted);
  } catch (const std::exception& e) {
    reporter.reset();
    std::fprintf(stderr, "furrow: %s\n", e.what());
    return g_interrupted.load() ? kInterrupted : kNodeFailed;
  }
  size_t tasks = 0;
  std::vector<std::string> ids;
  for (auto& j : sub->jobs) tasks += std::max<size_t>(1, j.tasks), ids.push_back(j.id);
  reporter->message(false, fmt::format("submitted {} Slurm job{} ({} task{}): {}", sub->jobs.size(), sub->jobs.size() == 1 ? "" : "s",
                                       tasks, tasks == 1 ? "" : "s", fmt::join(ids, " ")));
  return kGoOn;
}

// --detach: the jobs on stdout, what to do next on stderr.
int say_detached(const Submission& sub, const RunArgs& a, const fs::path& out_dir) {
  for (auto& j : sub.jobs)
    std::printf("%s\t%s%s\n", j.id.c_str(), j.name.c_str(), j.tasks ? fmt::format(" (array of {})", j.tasks).c_str() : "");
  std::fprintf(stderr, "follow them: furrow status %s\nexport when done: furrow run %s --out %s (same --set and --cache)\n",
               out_dir.c_str(), a.graph.c_str(), out_dir.c_str());
  return kOk;
}

// Gathers what the jobs left in the cache: nodes they computed are found
// cached (a foreach node's sequence is assembled from its frames); what
// failed or was cancelled stays so, and its dependents are skipped.
void gather(Executor& ex, const ClusterOutcome& outcome, bool finished) {
  for (auto& [i, r] : outcome.results)
    if (r.status != NodeStatus::Computed) ex.set_result(i, r);
  if (finished) ex.run();
  for (auto& [i, r] : outcome.results)
    if (r.status == NodeStatus::Computed) {
      const NodeStatus here = ex.results()[i].status;
      if (!finished || here == NodeStatus::Computed || here == NodeStatus::Cached) ex.set_result(i, r);
    }
}

}  // namespace

int cmd_run_slurm(const Common& c, const RunArgs& a) {
  install_interrupt_handler();
  const auto t0 = std::chrono::steady_clock::now();
  const std::string started = iso_now();
  auto g = load_checked_graph(c, a.graph);
  if (!g) return kUsage;
  auto planned = plan_of(*g, a.graph);
  if (!planned) return kUsage;
  const Plan& plan = *planned;
  SlurmClient slurm;
  if (!SlurmClient::available()) {
    std::fprintf(stderr, "furrow: --executor slurm needs sbatch, squeue and scancel on PATH (a Slurm login node; "
                         "scripts/local-slurm.sh start gives a local cluster)\n");
    return kUsage;
  }
  const fs::path out_dir = fs::absolute(a.out.empty() ? fs::path("out") / fs::path(a.graph).stem() : fs::path(a.out));
  auto reporter = make_console_reporter(plan, isatty(STDERR_FILENO), a.quiet);
  DiskCache cache(default_cache_root(c.cache), [&](const std::string& m) { reporter->message(true, m); });
  cache.take_lease();  // the jobs hold their own; this process reads their outputs at the end

  std::optional<Submission> sub;
  if (const int failed = submit_or_attach(c, a, plan, cache, out_dir, slurm, reporter, sub); failed != kGoOn) return failed;
  if (sub && a.detach) {
    reporter.reset();
    return say_detached(*sub, a, out_dir);
  }

  std::vector<JobView> views = sub ? views_of(*sub) : std::vector<JobView>{};
  const bool finished = watch_jobs(views, plan, cache, slurm, out_dir, *reporter, WatchOptions{a.keep_going, a.poll_seconds},
                                   g_interrupted);
  const ClusterOutcome outcome = outcome_of(views, plan, out_dir);
  RunOptions opts;
  opts.jobs = a.jobs;
  opts.keep_going = a.keep_going;
  opts.interrupt = &g_interrupted;
  Executor ex(plan, cache, opts, *reporter);
  gather(ex, outcome, finished);

  RunInfo info;
  info.out_dir = out_dir;
  info.sets = c.sets;
  info.jobs = a.jobs;
  info.started = started;
  info.executor = "slurm";
  info.node_extras = outcome.extras;
  const bool exported = export_and_summarize(plan, ex, info, reporter, t0);
  write_run_page(c, info.out_dir);
  if (!finished || ex.interrupted()) return kInterrupted;
  if (ex.failed() || !exported) return kNodeFailed;
  return kOk;
}

}  // namespace furrow::cli

// furrow job: one Slurm job or array task of a `furrow run --executor slurm`.
// It loads the same graph with the same --set and plugins, checks that the
// nodes it was given still have the keys they were submitted with (the
// graph file may have been edited since), computes only them (an array task
// only its chunks of frames) into the shared cache, and writes its result
// record into the run folder as its last act: what the submitting process
// reads to know what happened, independent of Slurm's accounting.
#include <chrono>
#include <cstdlib>
#include <fmt/format.h>
#include <map>
#include <unistd.h>

#include "base/io/this_process.h"
#include "graph/run/progress.h"
#include "graph/run/scheduler.h"
#include "graph/store/cache.h"
#include "runner/cli.h"
#include "runner/cluster_records.h"
#include "runner/graph_setup.h"

namespace furrow::cli {

namespace {
std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}
// The name Slurm knows this job by: "123_4" for an array task, "123" for a job.
std::string this_job_name() {
  const std::string array = env_or("SLURM_ARRAY_JOB_ID", ""), task = env_or("SLURM_ARRAY_TASK_ID", "");
  if (!array.empty() && !task.empty()) return array + "_" + task;
  return env_or("SLURM_JOB_ID", fmt::format("local_{}", ::getpid()));
}
}  // namespace

namespace {

// The job's nodes, checked against the plan as it is now (the same ids and
// keys it was submitted with), into `only` (an array task: its chunk of a
// foreach node's frames). Returns why the job cannot run, or "".
std::string select_work(const Plan& plan, const JobArgs& a, WorkSelection& only, std::vector<size_t>& mine) {
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < plan.nodes.size(); ++i) index[plan.nodes[i].id] = i;
  long task = a.task;
  if (task < 0 && a.tasks > 0) {
    const std::string t = env_or("SLURM_ARRAY_TASK_ID", "");
    if (t.empty()) return "an array task needs --task or $SLURM_ARRAY_TASK_ID";
    task = std::strtol(t.c_str(), nullptr, 10);
  }
  if (a.tasks > 0 && (task < 0 || size_t(task) >= a.tasks)) return fmt::format("task {} is outside the array's 0..{}", task, a.tasks - 1);
  for (size_t k = 0; k < a.nodes.size(); ++k) {
    auto it = index.find(a.nodes[k]);
    if (it == index.end()) return fmt::format("the graph has no node '{}' now: it changed since the run was submitted", a.nodes[k]);
    const PlanNode& pn = plan.nodes[it->second];
    if (k < a.keys.size() && pn.key.hex() != a.keys[k])
      return fmt::format("node '{}' has another key now ({}; submitted as {}): the graph, a --set or an input file changed "
                         "since the run was submitted", pn.id, pn.key.short_hex(), a.keys[k].substr(0, 12));
    if (a.tasks > 0 && pn.foreach()) only.select(it->second, FrameChunks{a.frames_per_task, size_t(task), a.tasks});
    else only.select(it->second);
    mine.push_back(it->second);
  }
  return "";
}

// What the job's record says of one of its nodes.
NodeOutcome outcome_of(const std::string& id, const NodeResult& r, bool interrupted) {
  NodeOutcome n;
  n.id = id;
  n.status = interrupted && r.status == NodeStatus::Skipped ? "interrupted" : status_name(r.status);
  n.seconds = r.seconds;
  n.frames = r.frames;
  n.frames_reused = r.frames_cached;
  n.sequence_frames = r.sequence_frames;
  n.partial = r.partial;
  n.error = r.error;
  return n;
}

}  // namespace

int cmd_job(const Common& c, const JobArgs& a) {
  install_interrupt_handler();
  const auto t0 = std::chrono::steady_clock::now();
  TaskRecord rec;
  rec.job = this_job_name();
  rec.host = host_name();
  auto finish = [&](const std::string& status, int code) {
    rec.status = status;
    rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    try {
      write_task_record(a.record_dir, rec);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "furrow job: the result record cannot be written: %s\n", e.what());
      return code == 0 ? 1 : code;
    }
    return code;
  };
  auto refuse = [&](const std::string& why) {
    std::fprintf(stderr, "furrow job: %s\n", why.c_str());
    for (auto& id : a.nodes) rec.nodes.push_back(NodeOutcome{id, "failed", 0, 0, 0, 0, false, why});
    return finish("failed", kUsage);
  };

  auto g = load_checked_graph(c, a.graph);
  if (!g) return refuse("the graph does not load (see this job's log)");
  auto planned = plan_of(*g, a.graph);
  if (!planned) return refuse("the graph does not plan (see this job's log)");
  const Plan& plan = *planned;

  WorkSelection only(plan.nodes.size());
  std::vector<size_t> mine;
  if (const std::string why = select_work(plan, a, only, mine); !why.empty()) return refuse(why);

  RunOptions opts;
  opts.jobs = a.jobs;
  opts.interrupt = &g_interrupted;
  opts.only = &only;
  opts.rank_command = rank_command(c);
  // A job of several Slurm tasks is a node with ranks: srun starts ranks
  // 1.. on the tasks Slurm placed, this process is rank 0.
  if (std::atoi(env_or("SLURM_NTASKS", "1").c_str()) > 1 && !env_or("SLURM_JOB_ID", "").empty()) opts.rank_launch = RankLaunch::Srun;
  auto reporter = make_console_reporter(plan, false, false);
  DiskCache cache(default_cache_root(c.cache), [&](const std::string& m) { reporter->message(true, m); });
  cache.take_lease();
  Executor ex(plan, cache, opts, *reporter);
  ex.run();
  reporter.reset();
  for (size_t i : mine) {
    rec.nodes.push_back(outcome_of(plan.nodes[i].id, ex.results()[i], ex.interrupted()));
    rec.nodes.back().ranks = ex.results()[i].ranks;
  }
  std::fputs(("\n" + summary_table(plan, ex.results())).c_str(), stderr);
  if (ex.interrupted()) return finish("interrupted", kInterrupted);
  bool failed = false;
  for (auto& n : rec.nodes) failed = failed || (n.status != "computed" && n.status != "cached");
  return finish(failed ? "failed" : "ok", failed ? kNodeFailed : kOk);
}

}  // namespace furrow::cli

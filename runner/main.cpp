// furrow: run, validate and inspect Furrow graphs.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include "base/io/one_blas_thread.h"
#include "graph/api/plugin.h"
#include "graph/run/run_record.h"
#include "graph/store/cache.h"
#include "nodes/adapters/builtin_module.h"
#include "runner/cli.h"

namespace furrow::cli {

std::atomic<bool> g_interrupted{false};

static void on_sigint(int) {
  if (g_interrupted.exchange(true)) _exit(kInterrupted);  // a second Ctrl-C leaves at once
  const char msg[] = "\nfurrow: interrupted, stopping (cache entries stay whole; Ctrl-C again to quit now)\n";
  ssize_t ignored = write(STDERR_FILENO, msg, sizeof(msg) - 1);
  (void)ignored;
}

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool load_nodes(const Common& c) {
  try {
    builtin_registry();
    load_plugins(c.plugins);
    return true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow: %s\n", e.what());
    return false;
  }
}

}  // namespace furrow::cli

namespace {

using namespace furrow::cli;

// Every subcommand and what CLI11 fills in for it.
struct Commands {
  Common common;
  RunArgs run;
  JobArgs job;
  PickArgs pick;
  DiffArgs diff;
  RankArgs rank;
  std::string graph, type, status_dir, report_dir, action, max_size, cache_group;
  bool keys = false;
  CLI::App *r = nullptr, *v = nullptr, *e = nullptr, *d = nullptr, *n = nullptr, *ds = nullptr, *jb = nullptr, *st = nullptr, *rp = nullptr,
           *pk = nullptr, *df = nullptr, *c = nullptr, *rk = nullptr;

  void add_common(CLI::App* sub, bool with_sets) {
    sub->add_option("--plugin", common.plugins, "load a plugin library (repeatable; also $FURROW_PLUGIN_PATH)");
    sub->add_option("--cache", common.cache, "cache folder (default $FURROW_CACHE or .furrow/cache)");
    if (with_sets) sub->add_option("--set", common.sets, "override a var (name=value) or a node param (node.param=value)");
  }

  void declare_run(CLI::App& app) {
    r = app.add_subcommand("run", "run a graph, export its outputs and write run.json");
    r->add_option("graph", run.graph, "graph file (YAML)")->required();
    r->add_option("--out,-o", run.out, "run folder (default out/<graph name>)");
    r->add_option("--jobs,-j", run.jobs, "parallel jobs (threads)")->check(CLI::Range(1, 1024));
    r->add_flag("--keep-going,-k", run.keep_going, "after a failure, finish the independent branches");
    r->add_option("--mem-limit", run.mem_limit, "in-memory value cache budget (e.g. 512M, 4G)");
    r->add_option("--frames-in-flight", run.frames_in_flight, "max foreach frames in flight (default 2 x jobs)");
    r->add_flag("--quiet,-q", run.quiet, "only warnings, errors and the summary");
    r->add_option("--executor", run.executor, "where the work runs: local (threads here) or slurm (jobs; README: On a cluster)")
        ->check(CLI::IsMember({"local", "slurm"}));
    r->add_option("--slurm-arg", run.slurm_args, "an sbatch option for every job, e.g. --slurm-arg=--partition=short (repeatable)")
        ->allow_extra_args(false);
    r->add_option("--frames-per-task", run.frames_per_task, "frames per foreach array task (slurm) or chunk (--shard)")
        ->check(CLI::Range(1, 1000000));
    r->add_flag("--detach", run.detach, "slurm: return once the jobs are submitted (then: furrow status DIR)");
    r->add_option("--shard", run.shard, "compute only part I of N (I/N) into the shared cache; export nothing");
    r->add_option("--poll", run.poll_seconds, "slurm: seconds between squeue calls")->check(CLI::Range(0.1, 600.0));
    add_common(r, true);
  }

  // The commands that read a graph or the node types without computing.
  void declare_inspection(CLI::App& app) {
    v = app.add_subcommand("validate", "check a graph without computing anything");
    v->add_option("graph", graph, "graph file")->required();
    add_common(v, true);
    e = app.add_subcommand("explain", "say per node whether a run would use the cache or recompute, and why");
    e->add_option("graph", graph, "graph file")->required();
    e->add_flag("--keys", keys, "also print each node's cache key (two graphs with the same keys compute the same)");
    add_common(e, true);
    d = app.add_subcommand("dot", "print the graph as Graphviz text, nodes coloured by cache state");
    d->add_option("graph", graph, "graph file")->required();
    add_common(d, true);
    n = app.add_subcommand("nodes", "list every node type, plugins included");
    add_common(n, false);
    ds = app.add_subcommand("describe", "show a node type's ports, params and docs");
    ds->add_option("type", type, "node type")->required();
    add_common(ds, false);
  }

  // What a Slurm submission runs and how it stands.
  void declare_cluster(CLI::App& app) {
    jb = app.add_subcommand("job", "internal: what one Slurm job or array task of `run --executor slurm` runs");
    jb->group("");  // not listed in --help: users never type it
    jb->add_option("graph", job.graph, "graph file")->required();
    jb->add_option("--node", job.nodes, "plan node id (repeatable, in order)")->required();
    jb->add_option("--key", job.keys, "the key each --node was submitted with");
    jb->add_option("--frames-per-task", job.frames_per_task, "an array task's chunk of frames");
    jb->add_option("--tasks", job.tasks, "the array's task count");
    jb->add_option("--task", job.task, "this task (default $SLURM_ARRAY_TASK_ID)");
    jb->add_option("--record", job.record_dir, "folder for the result record")->required();
    jb->add_option("--jobs,-j", job.jobs, "threads")->check(CLI::Range(1, 1024));
    add_common(jb, true);
    rk = app.add_subcommand("rank", "internal: one of the other ranks of a node that computes in several processes");
    rk->group("");  // started by the engine (or srun), never typed
    rk->add_option("task", rank.task, "the attempt's task.json")->required();
    rk->add_option("--rank", rank.rank, "this rank (1 .. ranks - 1)")->check(CLI::Range(1, 4096));
    rk->add_option("--rank-offset", rank.rank_offset, "under srun: rank = $SLURM_PROCID + this");
    add_common(rk, false);
    st = app.add_subcommand("status", "where a Slurm submission into a run folder stands (after run --detach)");
    st->add_option("dir", status_dir, "run folder")->required();
    add_common(st, false);
  }

  // Run folders, landmark picking and the cache.
  void declare_tools(CLI::App& app) {
    rp = app.add_subcommand("report", "write (again) a run folder's page, DIR/index.html: graph, timeline, metrics, "
                                      "pictures, training curves, 3D viewer");
    rp->add_option("dir", report_dir, "run folder (with run.json)")->required();
    add_common(rp, false);
    pk = app.add_subcommand("pick", "write a page that places a mesh's 68 landmarks by clicking (offline, in a browser) "
                                    "and saves target_landmarks.csv");
    pk->add_option("mesh", pick.mesh, "the mesh (OBJ or PLY)")->required();
    pk->add_option("--out", pick.out, "the page's folder (default: MESH's stem + _pick, here)");
    pk->add_option("--landmarks", pick.landmarks, "a landmark list to start from, e.g. a run's target_landmarks.csv");
    df = app.add_subcommand("diff", "compare two run folders: the vars, params and graph that differ, the nodes below "
                                    "them, the outputs and metrics side by side, and a page of both runs' pictures");
    df->add_option("a", diff.a, "the first run folder")->required();
    df->add_option("b", diff.b, "the second run folder")->required();
    df->add_option("--out", diff.out, "the page's folder (default: A_vs_B beside B)");
    df->add_flag("--all", diff.all_metrics, "list every metric, not only those that changed");
    c = app.add_subcommand("cache", "inspect or trim the cache: ls | du | gc --max-size S | clear | init --group G");
    c->add_option("action", action, "ls, du, gc, clear or init")->required()->check(CLI::IsMember({"ls", "du", "gc", "clear", "init"}));
    c->add_option("--max-size", max_size, "gc: keep at most this much (e.g. 10G)");
    c->add_option("--group", cache_group, "init: a cache the members of this Unix group share (folders setgid, files group-writable)");
    add_common(c, false);
  }

  int dispatch() {
    if (r->parsed()) return cmd_run(common, run);
    if (v->parsed()) return cmd_validate(common, graph);
    if (e->parsed()) return cmd_explain(common, graph, keys);
    if (d->parsed()) return cmd_dot(common, graph);
    if (n->parsed()) return cmd_nodes(common);
    if (ds->parsed()) return cmd_describe(common, type);
    if (c->parsed()) return cmd_cache(common, action, max_size, cache_group);
    if (jb->parsed()) return cmd_job(common, job);
    if (rk->parsed()) return cmd_rank(common, rank);
    if (st->parsed()) return cmd_status(common, status_dir);
    if (rp->parsed()) return cmd_report(common, report_dir);
    if (pk->parsed()) return cmd_pick(pick);
    if (df->parsed()) return cmd_diff(diff);
    return kUsage;
  }
};

}  // namespace

int main(int argc, char** argv) {
  furrow::run_with_one_blas_thread(argv);  // may run this program again, once
  CLI::App app{"furrow: dataflow graphs that synthesize and transfer face wrinkles.\n"
               "Exit status: 0 success, 1 a node failed, 2 invalid graph or usage, 130 interrupted."};
  app.set_version_flag("--version", furrow::furrow_version() + " (" + furrow::furrow_git_revision() + ")");
  app.require_subcommand(1);
  Commands commands;
  commands.declare_run(app);
  commands.declare_inspection(app);
  commands.declare_cluster(app);
  commands.declare_tools(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& err) {
    int code = app.exit(err);
    return code == 0 ? 0 : kUsage;
  }
  // One handler for whatever a command lets escape, so nothing ends in
  // std::terminate (exit 134, no file named): a folder that cannot be made
  // or read (a --cache that is a regular file, a read-only place) is a usage
  // error naming the path; anything else, a failure with its message.
  try {
    return commands.dispatch();
  } catch (const std::filesystem::filesystem_error& err) {
    std::fprintf(stderr, "furrow: %s\n", err.what());
    return kUsage;
  } catch (const furrow::CacheUnusable& err) {
    std::fprintf(stderr, "furrow: error: %s\n", err.what());
    return kUsage;
  } catch (const std::exception& err) {
    std::fprintf(stderr, "furrow: error: %s\n", err.what());
    return 1;
  }
}

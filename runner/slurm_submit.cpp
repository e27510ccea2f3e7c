#include "runner/slurm_submit.h"

#include <fmt/format.h>
#include <sys/stat.h>

#include <stdexcept>

#include "base/io/atomic_file.h"
#include "runner/graph_setup.h"

namespace fs = std::filesystem;

namespace furrow::cli {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

namespace {
// A job name as a file name: what a path or a shell would read as structure replaced.
std::string file_stem(const std::string& name) {
  std::string out;
  for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ? c : '_';
  return out.substr(0, 80);
}

int cpus_of(const JobSpec& j) { return j.resources.cpus > 0 ? j.resources.cpus : 1; }

std::string job_script(const SubmitContext& ctx, const JobSpec& j) {
  std::vector<std::string> argv{ctx.furrow_exe.string(), "job", ctx.graph.string(), "--cache", ctx.cache.string(),
                                "--record", results_dir(ctx.run_dir).string(), "--jobs", std::to_string(cpus_of(j))};
  for (size_t i : j.nodes) {
    argv.insert(argv.end(), {"--node", ctx.plan.nodes[i].id, "--key", ctx.plan.nodes[i].key.hex()});
  }
  if (j.array()) argv.insert(argv.end(), {"--frames-per-task", std::to_string(j.frames_per_task), "--tasks", std::to_string(j.tasks)});
  for (auto& s : ctx.common.sets) argv.insert(argv.end(), {"--set", s});
  for (auto& p : ctx.common.plugins) argv.insert(argv.end(), {"--plugin", fs::absolute(p).string()});
  std::string cmd = "exec";
  for (auto& a : argv) cmd += " " + shell_quote(a);
  std::string nodes;
  for (size_t i : j.nodes) nodes += (nodes.empty() ? "" : ", ") + ctx.plan.nodes[i].id;
  return fmt::format("#!/bin/sh\n# Furrow: {} of {} ({}).\n# Written by `furrow run --executor slurm`; runs the node(s) into the shared cache.\n{}\n",
                     nodes, ctx.graph.string(), j.array() ? fmt::format("array of {} tasks, {} frames each", j.tasks, j.frames_per_task) : "one job",
                     cmd);
}
}  // namespace

Submission submit_jobs(const SubmitContext& ctx, const std::vector<JobSpec>& jobs, const SlurmClient& slurm,
                       const std::atomic<bool>& interrupted) {
  Submission sub;
  sub.graph = ctx.graph.string();
  sub.graph_hash = ctx.plan.graph->file_hash;
  sub.cache = ctx.cache.string();
  sub.submitted = iso_now();
  sub.sets = ctx.common.sets;
  sub.plugins = ctx.common.plugins;
  const fs::path dir = slurm_dir(ctx.run_dir);
  fs::create_directories(dir / "jobs");
  fs::create_directories(dir / "logs");
  fs::create_directories(results_dir(ctx.run_dir));
  auto cancel_all = [&] {
    std::vector<std::string> ids;
    for (auto& sj : sub.jobs) ids.push_back(sj.id);
    slurm.cancel(ids);
  };
  for (size_t k = 0; k < jobs.size(); ++k) {
    if (interrupted.load()) {
      cancel_all();
      throw std::runtime_error("interrupted while submitting: the jobs submitted so far were cancelled");
    }
    const JobSpec& j = jobs[k];
    const std::string stem = fmt::format("{:03}_{}", k, file_stem(j.name));
    const fs::path script = dir / "jobs" / (stem + ".sh");
    write_file_atomic(script, job_script(ctx, j));
    ::chmod(script.c_str(), 0755);
    SubmittedJob sj;
    sj.name = j.name;
    for (size_t i : j.nodes) sj.nodes.push_back(ctx.plan.nodes[i].id), sj.keys.push_back(ctx.plan.nodes[i].key.hex());
    sj.tasks = j.tasks;
    sj.frames_per_task = j.frames_per_task;
    sj.frames = j.frames;
    for (size_t a : j.after) sj.after.push_back(sub.jobs.at(a).id);
    sj.log = (dir / "logs" / (stem + (j.array() ? "_%A_%a.out" : "_%j.out"))).string();

    // The run's defaults first, so that a node's own resources win.
    std::vector<std::string> args = ctx.args.slurm_args;
    args.push_back("--job-name=furrow:" + j.name);
    args.push_back("--output=" + sj.log);
    args.push_back("--chdir=" + ctx.cwd.string());
    args.push_back("--cpus-per-task=" + std::to_string(cpus_of(j)));
    // A node with ranks: one task per rank, the batch script's process rank 0.
    if (j.ranks > 1) args.push_back("--ntasks=" + std::to_string(j.ranks));
    if (!j.resources.mem.empty()) args.push_back("--mem=" + j.resources.mem);
    if (!j.resources.time.empty()) args.push_back("--time=" + j.resources.time);
    if (j.array()) args.push_back(fmt::format("--array=0-{}", j.tasks - 1));
    if (!sj.after.empty()) {
      std::string dep = "--dependency=afterok";
      for (auto& id : sj.after) dep += ":" + id;
      args.push_back(dep);
      args.push_back("--kill-on-invalid-dep=yes");
    }
    try {
      sj.id = slurm.submit(args, script);
    } catch (const std::exception&) {
      cancel_all();
      throw;
    }
    sub.jobs.push_back(sj);
    write_submission(ctx.run_dir, sub);
  }
  return sub;
}

}  // namespace furrow::cli

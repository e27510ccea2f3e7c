// furrow status DIR: where a Slurm submission into run folder DIR stands
// (a detached one, or one whose submitting process is gone), from squeue
// and the result records its jobs wrote.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "runner/cli.h"
#include "runner/cluster_records.h"
#include "runner/slurm_watch.h"

namespace fs = std::filesystem;

namespace furrow::cli {

int cmd_status(const Common&, const std::string& run_dir) {
  std::optional<Submission> sub;
  try {
    sub = read_submission(run_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow: %s\n", e.what());
    return kUsage;
  }
  if (!sub) {
    std::fprintf(stderr, "furrow: %s has no Slurm submission (%s is missing)\n", run_dir.c_str(),
                 (slurm_dir(run_dir) / "submission.json").c_str());
    return kUsage;
  }
  std::vector<JobView> views = views_of(*sub);
  SlurmClient slurm;
  if (SlurmClient::available()) {
    try {
      refresh(views, slurm, run_dir);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "furrow: %s; showing the result records only\n", e.what());
    }
  } else {
    std::fprintf(stderr, "furrow: squeue is not on PATH; showing the result records only\n");
  }
  std::printf("%s: submitted %s, graph %s\n", run_dir.c_str(), sub->submitted.c_str(), sub->graph.c_str());
  size_t w = 4;
  for (auto& v : views) w = std::max(w, v.job.name.size());
  std::map<TaskState, size_t> total;
  for (auto& v : views) {
    std::map<TaskState, size_t> n;
    std::set<std::string> hosts;
    std::string why;
    for (auto& t : v.tasks) {
      ++n[t.state], ++total[t.state];
      if (!t.host.empty()) hosts.insert(t.host);
      if (why.empty() && t.state == TaskState::Failed) {
        why = t.why;
        if (t.record)
          for (auto& nd : t.record->nodes)
            if (!nd.error.empty()) why = nd.error;
      }
      if (why.empty() && t.state == TaskState::Queued && !t.why.empty()) why = "waiting: " + t.why;
    }
    std::string state;
    for (TaskState s : {TaskState::Done, TaskState::Running, TaskState::Queued, TaskState::Failed, TaskState::Cancelled})
      if (n[s]) state += fmt::format("{}{} {}", state.empty() ? "" : ", ", n[s], state_name(s));
    std::printf("%-10s %-*s %s%s%s\n", v.job.id.c_str(), int(w), v.job.name.c_str(), state.c_str(),
                hosts.empty() ? "" : fmt::format("  on {}", fmt::join(hosts, ",")).c_str(), why.empty() ? "" : ("  " + why).c_str());
  }
  const size_t tasks = [&] { size_t s = 0; for (auto& v : views) s += v.tasks.size(); return s; }();
  if (total[TaskState::Done] == tasks)
    std::printf("all %zu tasks done: `furrow run %s --out %s` (with the same --set and --cache) exports the results\n", tasks,
                sub->graph.c_str(), run_dir.c_str());
  else if (total[TaskState::Failed] + total[TaskState::Cancelled] > 0)
    std::printf("%zu of %zu tasks failed or were cancelled: `furrow run` again computes only what is missing\n",
                total[TaskState::Failed] + total[TaskState::Cancelled], tasks);
  return kOk;
}

}  // namespace furrow::cli

#include "runner/slurm_watch.h"

#include <fmt/format.h>

#include <chrono>
#include <set>
#include <thread>

#include "graph/api/registry.h"

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace furrow::cli {

namespace {
// Slurm states in which a job has ended.
bool ended(const std::string& s) {
  static const std::set<std::string> e{"COMPLETED", "FAILED",   "CANCELLED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL",
                                       "PREEMPTED", "BOOT_FAIL", "DEADLINE",  "REVOKED", "SPECIAL_EXIT"};
  return e.count(s.substr(0, s.find(' '))) > 0;
}
// A task that has left the queue (or ended there) without a record gets a
// few polls to show one: a record is written just before the process exits,
// and a shared filesystem can show it late.
constexpr int kGracePolls = 4;

size_t frames_in_cache(const PlanNode& pn, const DiskCache& cache, size_t n) {
  const std::string port = pn.def->type->spec.outputs().empty() ? "" : pn.def->type->spec.outputs().front().name;
  if (port.empty()) return 0;
  cache.scan_packs(pn.key);  // what the tasks appended since the last poll
  size_t got = 0;
  for (size_t f = 0; f < n; ++f) got += cache.has_frame(output_key(frame_key(pn.key, f), port));
  return got;
}

// Which frames task t of an array takes: "8-15", or "0-3, 12-15, ..." where it takes several chunks.
std::string frames_of_task(const SubmittedJob& j, size_t t) {
  if (j.tasks == 0) return "";
  std::vector<std::string> parts;
  const size_t n = j.frames.value_or(0);
  for (size_t c = t; n == 0 ? c == t : c * j.frames_per_task < n; c += j.tasks) {
    const size_t a = c * j.frames_per_task, b = n ? std::min(n, a + j.frames_per_task) - 1 : a + j.frames_per_task - 1;
    parts.push_back(fmt::format("{}-{}", a, b));
    if (parts.size() == 4) { parts.push_back("..."); break; }
  }
  return fmt::format("{}", fmt::join(parts, ", "));
}
}  // namespace

const char* state_name(TaskState s) {
  switch (s) {
    case TaskState::Queued: return "queued";
    case TaskState::Running: return "running";
    case TaskState::Done: return "done";
    case TaskState::Failed: return "failed";
    case TaskState::Cancelled: return "cancelled";
  }
  return "?";
}

std::vector<JobView> views_of(const Submission& s) {
  std::vector<JobView> out;
  for (auto& j : s.jobs) {
    JobView v;
    v.job = j;
    for (auto& id : task_ids(j)) {
      TaskView t;
      t.id = id;
      v.tasks.push_back(t);
    }
    out.push_back(v);
  }
  return out;
}

void refresh(std::vector<JobView>& jobs, const SlurmClient& slurm, const fs::path& run_dir) {
  std::vector<std::string> ask;
  for (auto& j : jobs)
    if (!j.final()) ask.push_back(j.job.id);
  if (ask.empty()) return;
  const auto q = slurm.queue(ask);
  for (auto& j : jobs) {
    // A pending array may be listed as one line, "123_[0-5]".
    bool array_line_pending = false;
    for (auto& [id, t] : q)
      if (id.rfind(j.job.id + "_[", 0) == 0) array_line_pending = true;
    for (auto& t : j.tasks) {
      t.listed_active = false;
      if (t.final()) continue;
      if (auto rec = read_task_record(results_dir(run_dir) / (t.id + ".json"))) {
        t.record = rec;
        t.host = rec->host;
        t.state = rec->status == "ok" ? TaskState::Done : TaskState::Failed;
        if (t.state == TaskState::Failed) t.why = rec->status == "interrupted" ? "interrupted (cancelled?)" : "failed";
        continue;
      }
      auto it = q.find(t.id);
      if (it != q.end() && !ended(it->second.state)) {
        t.slurm_state = it->second.state;
        t.host = it->second.host;
        t.state = t.slurm_state == "PENDING" || t.slurm_state == "CONFIGURING" || t.slurm_state == "REQUEUED" ? TaskState::Queued
                                                                                                            : TaskState::Running;
        t.unaccounted = 0;
        t.listed_active = true;
        if (t.state == TaskState::Queued) t.why = it->second.reason;
        continue;
      }
      if (it == q.end() && array_line_pending) {
        t.listed_active = true;
        continue;
      }
      if (it != q.end()) t.slurm_state = it->second.state, t.why = it->second.reason;
      if (++t.unaccounted < kGracePolls) continue;
      if (t.slurm_state.empty())
        if (auto s = slurm.final_state(t.id)) t.slurm_state = *s;
      const std::string state = t.slurm_state.empty() ? "ended" : t.slurm_state;
      t.state = state.rfind("CANCELLED", 0) == 0 ? TaskState::Cancelled : TaskState::Failed;
      t.why = fmt::format("{} without a result record{}", state, t.why.empty() ? "" : " (" + t.why + ")");
    }
  }
}

namespace {

// What watch_jobs keeps between polls: which jobs were said to be queued,
// started, reported failed, and the progress last shown per job.
class JobWatcher {
 public:
  JobWatcher(std::vector<JobView>& jobs, const Plan& plan, const DiskCache& cache, const SlurmClient& slurm, const fs::path& run_dir,
             Reporter& reporter, const WatchOptions& opts, const std::atomic<bool>& interrupted)
      : jobs_(jobs), plan_(plan), cache_(cache), slurm_(slurm), run_dir_(run_dir), reporter_(reporter), opts_(opts),
        interrupted_(interrupted) {
    for (size_t i = 0; i < plan.nodes.size(); ++i) index_[plan.nodes[i].id] = i;
    for (size_t k = 0; k < jobs.size(); ++k) job_of_id_[jobs[k].job.id] = k;
  }

  bool run() {
    for (;;) {
      if (interrupted_.load()) {
        for (size_t k = 0; k < jobs_.size(); ++k) cancel(k, "interrupted");
        std::vector<std::string> ids;
        for (auto& j : jobs_) ids.push_back(j.job.id);
        reporter_.message(true, fmt::format("interrupted: cancelled the jobs of this run (scancel {})", fmt::join(ids, " ")));
        return false;
      }
      try {
        refresh(jobs_, slurm_, run_dir_);
      } catch (const std::exception& e) {
        reporter_.message(true, fmt::format("{} (asking again)", e.what()));  // a busy controller times out now and then
      }
      bool all_final = true;
      for (size_t k = 0; k < jobs_.size(); ++k) all_final = update(k) && all_final;
      if (all_final) return true;
      sleep_a_poll();
    }
  }

 private:
  // Job k's news since the last poll, said; whether it has ended.
  bool update(size_t k) {
    JobView& j = jobs_[k];
    bool running = false, failed = false;
    size_t tasks_done = 0;
    for (auto& t : j.tasks) {
      running = running || t.state == TaskState::Running || t.state == TaskState::Done;
      failed = failed || (t.final() && t.state != TaskState::Done && j.cancelled_why.empty());
      tasks_done += t.state == TaskState::Done;
    }
    if (!running && !j.final() && queued_said_.insert(k).second) say_queued(j);
    if (running && started_.insert(k).second)
      for (auto& id : j.job.nodes)
        if (index_.count(id)) reporter_.started(index_[id]);
    if (j.job.tasks > 0 && started_.count(k)) show_frames(k, tasks_done);
    if (failed && reported_.insert(k).second) report_failure(k);
    return j.final();
  }

  void say_queued(const JobView& j) {
    std::string why;
    for (auto& t : j.tasks)
      if (t.state == TaskState::Queued && !t.why.empty()) why = t.why;
    reporter_.message(false, fmt::format("{}: queued as Slurm job {}{}{}", j.job.name, j.job.id,
                                         j.job.tasks ? fmt::format(" ({} array tasks)", j.job.tasks) : "",
                                         why.empty() ? "" : fmt::format(", waiting: {}", why)));
  }

  // An array job's frames in the cache, a line when something moved.
  void show_frames(size_t k, size_t tasks_done) {
    const JobView& j = jobs_[k];
    const size_t first = index_.count(j.job.nodes.front()) ? index_[j.job.nodes.front()] : 0;
    const PlanNode& pn = plan_.nodes[first];
    size_t n = j.job.frames.value_or(0);
    for (auto& t : j.tasks)
      if (t.record && !t.record->nodes.empty()) n = std::max(n, t.record->nodes.front().sequence_frames);
    const size_t have = n > 0 ? frames_in_cache(pn, cache_, n) : 0;
    if (n > 0 && (have != shown_frames_[k] || tasks_done != shown_tasks_[k])) {
      shown_frames_[k] = have, shown_tasks_[k] = tasks_done;
      reporter_.progress(first, double(have), double(n), fmt::format("frames ({}/{} tasks done)", tasks_done, j.tasks.size()));
    }
  }

  // The first failed task's error, then the jobs to cancel: all others, or
  // (keep going) those waiting on this one.
  void report_failure(size_t k) {
    const JobView& j = jobs_[k];
    for (auto& t : j.tasks)
      if (t.final() && t.state != TaskState::Done) {
        std::string err = t.why;
        if (t.record)
          for (auto& n : t.record->nodes)
            if (!n.error.empty()) err = n.error;
        reporter_.message(true, fmt::format("{}: job {} {}: {}", j.job.name, t.id, state_name(t.state), err));
        break;
      }
    if (!opts_.keep_going) {
      for (size_t m = 0; m < jobs_.size(); ++m)
        if (m != k) cancel(m, "run stopped after a failure");
    } else {
      for (size_t m : dependents(k)) cancel(m, fmt::format("upstream job {} ({}) failed", j.job.id, j.job.name));
    }
  }

  void cancel(size_t k, const std::string& why) {
    JobView& j = jobs_[k];
    if (j.final() || !j.cancelled_why.empty()) return;
    j.cancelled_why = why;
    slurm_.cancel({j.job.id});
    for (auto& t : j.tasks)
      if (!t.final()) t.state = TaskState::Cancelled, t.why = why;
  }

  // Jobs waiting, directly or not, on job k.
  std::set<size_t> dependents(size_t k) {
    std::set<size_t> out{k};
    for (bool grew = true; grew;) {
      grew = false;
      for (size_t m = 0; m < jobs_.size(); ++m)
        for (auto& a : jobs_[m].job.after)
          if (out.count(job_of_id_[a]) && out.insert(m).second) grew = true;
    }
    out.erase(k);
    return out;
  }

  void sleep_a_poll() const {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(opts_.poll_seconds);
    while (std::chrono::steady_clock::now() < until && !interrupted_.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  std::vector<JobView>& jobs_;
  const Plan& plan_;
  const DiskCache& cache_;
  const SlurmClient& slurm_;
  const fs::path& run_dir_;
  Reporter& reporter_;
  const WatchOptions& opts_;
  const std::atomic<bool>& interrupted_;
  std::map<std::string, size_t> index_, job_of_id_;
  std::set<size_t> started_, reported_, queued_said_;
  std::map<size_t, size_t> shown_frames_, shown_tasks_;
};

}  // namespace

bool watch_jobs(std::vector<JobView>& jobs, const Plan& plan, const DiskCache& cache, const SlurmClient& slurm,
                const fs::path& run_dir, Reporter& reporter, const WatchOptions& opts, const std::atomic<bool>& interrupted) {
  return JobWatcher(jobs, plan, cache, slurm, run_dir, reporter, opts, interrupted).run();
}

ClusterOutcome outcome_of(const std::vector<JobView>& jobs, const Plan& plan, const fs::path& run_dir) {
  ClusterOutcome out;
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < plan.nodes.size(); ++i) index[plan.nodes[i].id] = i;
  for (auto& j : jobs) {
    for (size_t pos = 0; pos < j.job.nodes.size(); ++pos) {
      const std::string& id = j.job.nodes[pos];
      if (!index.count(id)) continue;
      NodeResult r;
      json tasks = json::array();
      std::string error, log_tail;
      bool all_done = true, cancelled = false, skipped_in_job = false;
      for (size_t t = 0; t < j.tasks.size(); ++t) {
        const TaskView& tv = j.tasks[t];
        json tj;
        tj["id"] = tv.id;
        tj["state"] = state_name(tv.state);
        if (!tv.host.empty()) tj["host"] = tv.host;
        if (j.job.tasks > 0) tj["frames"] = frames_of_task(j.job, t);
        const NodeOutcome* mine = nullptr;
        if (tv.record)
          for (auto& n : tv.record->nodes)
            if (n.id == id) mine = &n;
        if (mine) {
          tj["seconds"] = mine->seconds;
          if (!mine->ranks.empty()) tj["ranks"] = mine->ranks;
          r.seconds += mine->seconds;
          r.frames += mine->frames;
          r.frames_cached += mine->frames_reused;
          r.sequence_frames = std::max(r.sequence_frames, mine->sequence_frames);
        }
        // A job of several nodes can fail after its first ones computed.
        const bool ok = mine ? mine->status == "computed" || mine->status == "cached" : tv.state == TaskState::Done;
        skipped_in_job = skipped_in_job || (mine && (mine->status == "skipped" || mine->status == "pending"));
        if (!ok) {
          all_done = false;
          cancelled = cancelled || (tv.state == TaskState::Cancelled && !j.cancelled_why.empty());
          if (error.empty()) {
            if (mine && !mine->error.empty()) error = fmt::format("{}: {}", tv.id, mine->error);
            else error = fmt::format("{}: {}", tv.id, tv.why.empty() ? "failed" : tv.why);
            if (j.job.tasks > 0) error = fmt::format("{} (the task of frames {})", error, frames_of_task(j.job, t));
            std::string log = j.job.log;
            const auto us = tv.id.find('_');
            const std::string jobid = tv.id.substr(0, us), task = us == std::string::npos ? "" : tv.id.substr(us + 1);
            for (auto [pat, val] : {std::pair{"%A", jobid}, std::pair{"%a", task}, std::pair{"%j", jobid}})
              if (auto at = log.find(pat); at != std::string::npos) log.replace(at, 2, val);
            log_tail = tail_of(log, 15);
          }
        }
        tasks.push_back(tj);
      }
      if (all_done) {
        r.status = NodeStatus::Computed;
      } else if (cancelled || skipped_in_job) {
        r.status = NodeStatus::Skipped;
        r.error = !j.cancelled_why.empty() ? j.cancelled_why : error;
      } else {
        r.status = NodeStatus::Failed;
        r.error = error;
      }
      json slurm;
      slurm["job"] = j.job.id;
      slurm["tasks"] = tasks;
      json extra;
      extra["slurm"] = slurm;
      if (r.status == NodeStatus::Failed && !log_tail.empty()) extra["log_tail"] = log_tail;
      out.results[index[id]] = r;
      out.extras[id] = extra;
    }
  }
  return out;
}

}  // namespace furrow::cli

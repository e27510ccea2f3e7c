#include "graph/run/rank_processes.h"

#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <spawn.h>
#include <stdexcept>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace furrow {

namespace fs = std::filesystem;

namespace {
// Starts argv with stdout and stderr into `log`; throws when it cannot.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &files, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (rc != 0) throw std::runtime_error(fmt::format("cannot start '{}': {}", argv[0], std::strerror(rc)));
  return pid;
}
}  // namespace

RankProcesses::RankProcesses(const std::vector<std::string>& command, RankLaunch launch, const fs::path& folder, const fs::path& task_file,
                             int ranks, int threads) {
  if (command.empty()) throw std::runtime_error("this executor cannot start a node's other ranks (no rank command)");
  try {
    if (launch == RankLaunch::Srun) {
      // One step of ranks - 1 tasks; task t is rank t + 1 (furrow rank adds
      // --rank-offset to $SLURM_PROCID). Slurm kills the step when one dies.
      std::vector<std::string> argv{"srun", fmt::format("--ntasks={}", ranks - 1), "--kill-on-bad-exit=1",
                                    fmt::format("--cpus-per-task={}", threads)};
      argv.insert(argv.end(), command.begin(), command.end());
      argv.insert(argv.end(), {task_file.string(), "--rank-offset", "1"});
      Child c;
      c.name = ranks == 2 ? "rank 1 (srun)" : fmt::format("ranks 1-{} (srun)", ranks - 1);
      c.log = folder / "srun.log";
      c.pid = spawn(argv, c.log);
      children_.push_back(c);
      return;
    }
    for (int r = 1; r < ranks; ++r) {
      std::vector<std::string> argv = command;
      argv.insert(argv.end(), {task_file.string(), "--rank", std::to_string(r)});
      Child c;
      c.name = fmt::format("rank {}", r);
      c.log = folder / fmt::format("rank_{}.log", r);
      c.pid = spawn(argv, c.log);
      children_.push_back(c);
    }
  } catch (...) {
    stop_all();
    throw;
  }
}

RankProcesses::~RankProcesses() { stop_all(); }

bool RankProcesses::reap(Child& c, bool block) {
  if (c.done) return true;
  int status = 0;
  const pid_t r = ::waitpid(c.pid, &status, block ? 0 : WNOHANG);
  if (r == c.pid || (r < 0 && errno == ECHILD)) c.done = true, c.status = r == c.pid ? status : 0;
  return c.done;
}

std::string RankProcesses::ending(const Child& c) {
  if (WIFEXITED(c.status)) return WEXITSTATUS(c.status) == 0 ? "" : fmt::format("exited with status {}", WEXITSTATUS(c.status));
  if (WIFSIGNALED(c.status)) return fmt::format("was killed by signal {} ({})", WTERMSIG(c.status), strsignal(WTERMSIG(c.status)));
  return "ended";
}

bool RankProcesses::wait_started(const fs::path& folder, int ranks, double timeout_seconds, const std::function<bool()>& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 1; r < ranks; ++r) {
    const fs::path placement = folder / fmt::format("rank_{}.json", r);
    std::error_code ec;
    while (!fs::exists(placement, ec)) {
      for (auto& c : children_)
        if (reap(c, false)) {
          const std::string how = ending(c);
          throw std::runtime_error(
              fmt::format("{} {} before it started training (its log: {})", c.name, how.empty() ? "exited" : how, c.log.string()));
        }
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_seconds)
        throw std::runtime_error(
            fmt::format("rank {} did not start within {:.0f} s (its log: {})", r, timeout_seconds,
                        children_.size() == 1 ? children_[0].log.string() : (folder / fmt::format("rank_{}.log", r)).string()));
      if (stop()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  return true;
}

void RankProcesses::wait() {
  std::string failed;
  for (auto& c : children_) {
    reap(c, true);
    if (const std::string how = ending(c); !how.empty())
      failed += fmt::format("{}{} {} (its log: {})", failed.empty() ? "" : "; ", c.name, how, c.log.string());
  }
  if (!failed.empty()) throw std::runtime_error(failed);
}

std::string RankProcesses::failure(const std::string& what) {
  // A peer's death reaches rank 0 as a closed connection at once; give the
  // dead rank's exit a moment to be seen before naming the cause.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  std::string dead;
  while (dead.empty() && std::chrono::steady_clock::now() < until) {
    for (auto& c : children_)
      if (reap(c, false) && !ending(c).empty() && dead.empty())
        dead = fmt::format("{} {} (its log: {})", c.name, ending(c), c.log.string());
    if (dead.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  stop_all();
  if (dead.empty()) return what;
  return fmt::format("{}; rank 0 then failed: {}", dead, what);
}

void RankProcesses::stop_all() {
  for (auto& c : children_)
    if (!reap(c, false)) ::kill(c.pid, SIGTERM);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (auto& c : children_) {
    while (!reap(c, false) && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!c.done) ::kill(c.pid, SIGKILL), reap(c, true);
  }
}

std::vector<std::string> rank_placements(const fs::path& folder) {
  std::vector<std::string> out;
  std::error_code ec;
  for (int r = 0;; ++r) {
    const fs::path f = folder / fmt::format("rank_{}.json", r);
    if (!fs::exists(f, ec)) {
      if (r == 0) continue;  // rank 0 is the engine's own call
      break;
    }
    try {
      std::ifstream in(f);
      const auto j = nlohmann::json::parse(in);
      out.push_back(fmt::format("rank {} on {} (pid {})", r, j.value("host", "?"), j.value("pid", 0)));
    } catch (const std::exception&) {
      out.push_back(fmt::format("rank {}: {} unreadable", r, f.string()));
    }
  }
  return out;
}

}  // namespace furrow

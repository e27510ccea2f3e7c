#include "base/io/attempt_folder.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <fmt/format.h>
#include <unistd.h>

#include "base/io/stale_view.h"
#include "base/io/this_process.h"

namespace furrow {
namespace fs = std::filesystem;

std::string unique_attempt_name() {
  static std::atomic<uint64_t> count{0};
  return fmt::format("{}-{}-{}", host_name(), ::getpid(), count++);
}

namespace {
// The pid in a folder named HOST-PID-N by this host, or 0.
pid_t pid_of_this_host(const std::string& name) {
  const std::string prefix = host_name() + "-";
  if (name.rfind(prefix, 0) != 0) return 0;
  char* end = nullptr;
  const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
  return pid > 0 && end && *end == '-' ? pid_t(pid) : 0;
}
bool process_gone(pid_t pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }
}  // namespace

size_t remove_dead_attempts(const fs::path& parent) {
  size_t removed = 0;
  std::error_code ec;
  for (auto& e : fs::directory_iterator(parent, ec)) {
    const pid_t pid = pid_of_this_host(e.path().filename().string());
    if (pid > 0 && pid != ::getpid() && process_gone(pid) && fs::remove_all(e.path(), ec) > 0) ++removed;
  }
  return removed;
}

AttemptFolder::AttemptFolder(const fs::path& parent, OnExit on_exit) : on_exit_(on_exit) {
  make_folders(parent);  // under a work folder another client may have removed
  remove_dead_attempts(parent);
  path_ = parent / unique_attempt_name();
  make_folders(path_);
}

AttemptFolder::~AttemptFolder() {
  if (on_exit_ == OnExit::Remove) {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
}

}  // namespace furrow

#include "graph/store/run_lease.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <sys/file.h>
#include <unistd.h>

#include "base/io/this_process.h"

namespace fs = std::filesystem;

namespace furrow {

namespace {
fs::path lease_folder(const fs::path& root) { return root / "leases"; }
fs::path gate_file(const fs::path& root) { return lease_folder(root) / "gate"; }

// An open descriptor on `file` (made, with its folder, when missing).
int open_made(const fs::path& file, int flags) {
  int fd = ::open(file.c_str(), flags | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0 && errno == ENOENT) {
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    fd = ::open(file.c_str(), flags | O_CREAT | O_CLOEXEC, 0666);
  }
  if (fd < 0 && (errno == EACCES || errno == EPERM)) {
    const fs::path root = file.parent_path().parent_path();
    throw std::runtime_error(
        fmt::format("{}: cannot open: {}: the cache {} is another user's; to share it, its owner runs `furrow "
                    "cache init --group GROUP --cache {}` (GROUP: a Unix group of you both), or give --cache "
                    "a folder of your own",
                    file.string(), std::strerror(errno), root.string(), root.string()));
  }
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot open: {}", file.string(), std::strerror(errno)));
  return fd;
}

void lock(int fd, int how, const fs::path& file) {
  while (::flock(fd, how) != 0)
    if (errno != EINTR) throw std::runtime_error(fmt::format("{}: cannot lock: {}", file.string(), std::strerror(errno)));
}

void write_all(int fd, const std::string& s, const fs::path& file) {
  for (size_t off = 0; off < s.size();) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw std::runtime_error(fmt::format("{}: cannot record what this run uses ({}); free space in the cache's filesystem", file.string(),
                                           std::strerror(errno)));
    off += size_t(n);
  }
}
// f() with the gate held shared: beside other runs, never during a gc or
// clear. An own descriptor each time, as flock belongs to the open file and
// a run's threads would share one.
template <class F>
void with_gate_shared(const fs::path& root, const F& f) {
  const fs::path gate = gate_file(root);
  const int g = open_made(gate, O_RDONLY);
  try {
    lock(g, LOCK_SH, gate);
    f();
  } catch (...) {
    ::close(g);
    throw;
  }
  ::close(g);
}
}  // namespace

RunLease::RunLease(const fs::path& cache_root) : root_(cache_root) {
  static std::atomic<int> count{0};
  file_ = lease_folder(root_) / fmt::format("{}-{}-{}.lease", host_name(), ::getpid(), count++);
  // Made under the gate: a gc never sees it made and not yet locked (and
  // takes it for a dead run's).
  with_gate_shared(root_, [&] {
    fd_ = open_made(file_, O_WRONLY | O_APPEND | O_TRUNC);
    try {
      lock(fd_, LOCK_EX, file_);
      write_all(fd_,
                fmt::format("furrow lease: pid {} on {} since {:%Y-%m-%d %H:%M:%S}\n", ::getpid(), host_name(),
                            fmt::localtime(std::time(nullptr))),
                file_);
    } catch (...) {
      ::close(fd_);
      throw;
    }
  });
}

RunLease::~RunLease() {
  std::error_code ec;
  fs::remove(file_, ec);
  if (fd_ >= 0) ::close(fd_);
}

void RunLease::hold(const Key& k) {
  std::lock_guard<std::mutex> lk(mu_);
  if (held_.count(k)) return;
  with_gate_shared(root_, [&] { write_all(fd_, k.hex() + "\n", file_); });
  held_.insert(k);
}

GcGate::GcGate(const fs::path& cache_root) {
  const fs::path gate = gate_file(cache_root);
  fd_ = open_made(gate, O_RDONLY);
  lock(fd_, LOCK_EX, gate);
}

GcGate::~GcGate() {
  if (fd_ >= 0) ::close(fd_);
}

LiveLeases read_live_leases(const fs::path& cache_root) {
  LiveLeases live;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(lease_folder(cache_root), ec)) {
    if (e.path().extension() != ".lease") continue;
    const int fd = ::open(e.path().c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {  // nobody holds it: its run is gone
      fs::remove(e.path(), ec);
      ::close(fd);
      continue;
    }
    ::close(fd);
    std::ifstream in(e.path());
    std::string line;
    if (std::getline(in, line)) {
      const auto colon = line.find(": ");
      live.holders.push_back(colon == std::string::npos ? line : line.substr(colon + 2));
      long pid = 0;
      if (std::sscanf(line.c_str(), "furrow lease: pid %ld", &pid) == 1) live.pids.insert(pid);
    }
    while (std::getline(in, line)) {
      try {
        live.keys.insert(Key::from_hex(line));
      } catch (const std::invalid_argument&) {  // a line cut short as its run died: nothing to keep
      }
    }
  }
  return live;
}

}  // namespace furrow

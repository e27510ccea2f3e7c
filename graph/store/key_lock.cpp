#include "graph/store/key_lock.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/file.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

#include "base/io/stale_view.h"
#include "graph/api/node.h"

namespace furrow {

namespace {
int open_read_only(const std::filesystem::path& file) {
  // Read-only: flock needs no more, and another user's lock file in a
  // group's cache may not be writable.
  return ::open(file.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0666);
}

int open_lock_file(const std::filesystem::path& file, const std::function<bool()>& cancelled) {
  int fd = open_read_only(file), error = errno;
  if (fd < 0 && error == ENOENT) {  // a new cache: the folder first (not a stat per node)
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    fd = open_read_only(file), error = errno;
  }
  // Still "no such file" with the folder there: a lock file another
  // client's gc or clear removed, which this client still lists.
  for (StaleView view; fd < 0 && error == ENOENT && std::filesystem::is_directory(file.parent_path()) && view.wait();) {
    if (cancelled && cancelled()) throw Cancelled();
    fd = open_read_only(file), error = errno;
  }
  if (fd < 0) {
    std::string why = file.string() + ": cannot create the lock file: " + std::strerror(error);
    if (error == ENOENT)
      why += " for " + std::to_string(kStaleViewFor.count()) +
             " s, its folder there: this machine's view of a network filesystem is out of date (as after a gc or clear on "
             "another machine) and did not refresh; remount it, or mount it with shorter attribute caching";
    throw std::runtime_error(why);
  }
  return fd;
}

// Whether the open lock `fd` is still the file at `file` (gc may have removed it).
bool still_there(int fd, const std::filesystem::path& file) {
  struct stat held {
  }, now{};
  return ::fstat(fd, &held) == 0 && ::stat(file.c_str(), &now) == 0 && held.st_ino == now.st_ino && held.st_dev == now.st_dev;
}
}  // namespace

KeyLock::KeyLock(const std::filesystem::path& folder, const std::string& name, const std::function<bool()>& cancelled) {
  const std::filesystem::path file = folder / name;
  fd_ = open_lock_file(file, cancelled);
  for (;;) {
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) {
      if (still_there(fd_, file)) return;
      ::close(fd_);  // taken on a file gc removed meanwhile: the new one's turn
      fd_ = open_lock_file(file, cancelled);
      continue;
    }
    if (errno != EWOULDBLOCK && errno != EINTR) {
      const int e = errno;
      ::close(fd_);
      throw std::runtime_error(file.string() + ": cannot lock: " + std::strerror(e));
    }
    waited_ = true;
    if (cancelled && cancelled()) {
      ::close(fd_);
      throw Cancelled();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

KeyLock::~KeyLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

size_t remove_unheld_locks(const std::filesystem::path& folder) {
  size_t removed = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
    const int fd = ::open(e.path().c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0 && still_there(fd, e.path())) {  // nobody computes this key now
      std::filesystem::remove(e.path(), ec);
      removed += !ec;
    }
    ::close(fd);
  }
  return removed;
}

}  // namespace furrow

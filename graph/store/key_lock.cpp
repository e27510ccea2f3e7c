#include "graph/store/key_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "graph/api/node.h"

namespace furrow {

KeyLock::KeyLock(const std::filesystem::path& folder, const std::string& name, const std::function<bool()>& cancelled) {
  const std::filesystem::path file = folder / name;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0 && errno == ENOENT) {  // a new cache: the folder first (not a stat per node)
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  }
  if (fd_ < 0) throw std::runtime_error(file.string() + ": cannot create the lock file: " + std::strerror(errno));
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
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

}  // namespace furrow

#include "base/io/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "base/io/attempt_folder.h"

namespace furrow {

namespace {

// Whether `path` is a regular file holding exactly `bytes`: a rerun
// rewrites every export, page and record with what they already hold, and
// each rewrite costs two syncs and a rename (most of a warm rerun's time).
bool holds_exactly(const std::filesystem::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  struct stat st {};
  bool same = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && uint64_t(st.st_size) == bytes.size();
  char buf[65536];
  for (size_t off = 0; same && off < bytes.size();) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0 || size_t(n) > bytes.size() - off || std::memcmp(buf, bytes.data() + off, size_t(n)) != 0) same = false;
    else off += size_t(n);
  }
  ::close(fd);
  return same;
}

void write_atomic(const std::filesystem::path& path, std::string_view bytes, const std::filesystem::path& tmp_dir, bool sync) {
  namespace fs = std::filesystem;
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  if (holds_exactly(path, bytes)) return;
  // NAME.tmp.PID.HOST-PID-N: the pid first (gc keeps a live writer's), the
  // host after it (machines sharing a cache may share a pid, and one file
  // written by two at once would be neither's).
  auto tmp = tmp_dir.empty() ? path : tmp_dir / path.filename();
  tmp += ".tmp." + std::to_string(::getpid()) + "." + unique_attempt_name();
  auto fail = [&](int error) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw WriteError("cannot write " + path.string() + ": " + std::strerror(error), error);
  };
  {
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0 && errno == ENOENT) {  // its folder went (a clear): made again
      std::error_code ec;
      fs::create_directories(tmp.parent_path(), ec);
      fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    }
    if (fd < 0) fail(errno);
    size_t off = 0;
    while (off < bytes.size()) {
      ssize_t n = ::write(fd, bytes.data() + off, bytes.size() - off);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int error = n < 0 ? errno : ENOSPC;
        ::close(fd);
        fail(error);
      }
      off += static_cast<size_t>(n);
    }
    // On disk before the rename publishes it: after a power cut a renamed
    // entry is whole, never empty. close() can report a failed write too.
    const int synced = !sync || ::fdatasync(fd) == 0 ? 0 : errno;
    const int closed = ::close(fd) == 0 ? 0 : errno;
    if (synced || closed) fail(synced ? synced : closed);
  }
  std::error_code renamed;
  fs::rename(tmp, path, renamed);
  if (renamed) fail(renamed.value());
  if (!sync) return;
  // The rename itself reaches the disk with its folder's.
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes, const std::filesystem::path& tmp_dir) {
  write_atomic(path, bytes, tmp_dir, true);
}

void write_file_atomic_unsynced(const std::filesystem::path& path, std::string_view bytes,
                                const std::filesystem::path& tmp_dir) {
  write_atomic(path, bytes, tmp_dir, false);
}

void sync_filesystem(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open " + path.string() + " to sync it");
  const bool ok = ::syncfs(fd) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error("syncing the filesystem of " + path.string() + " failed (I/O error)");
}

}  // namespace furrow

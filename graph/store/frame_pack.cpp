#include "graph/store/frame_pack.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <random>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

#include "base/io/atomic_file.h"
#include "base/io/stale_view.h"

namespace fs = std::filesystem;

namespace furrow {

namespace {
constexpr char kPackMagic[8] = {'F', 'U', 'R', 'R', 'O', 'W', 'P', '\0'};
constexpr uint32_t kPackFormat = 1;
constexpr uint64_t kPackHeader = 12;

std::string errno_text() { return std::strerror(errno); }

// pid, a per-process count and a random tag: two processes (Slurm tasks on
// several machines share one cache, and may share a pid) never pick one name.
std::string unique_pack_name() {
  static std::atomic<uint64_t> count{0};
  static const uint64_t tag = std::random_device{}() ^ (uint64_t(std::random_device{}()) << 32);
  return fmt::format("{}-{}-{:016x}.frp", ::getpid(), count++, tag);
}

void write_all_at(int fd, const char* data, size_t n, uint64_t offset, const fs::path& file) {
  while (n > 0) {
    const ssize_t w = ::pwrite(fd, data, n, off_t(offset));
    if (w < 0 && errno == EINTR) continue;
    // errno kept: the cache says what a full disk means for it (DiskCache).
    if (w <= 0) {
      const int error = w < 0 ? errno : ENOSPC;
      throw WriteError(fmt::format("{}: write failed: {}", file.string(), w < 0 ? errno_text() : "no progress"), error);
    }
    data += w, n -= size_t(w), offset += uint64_t(w);
  }
}
}  // namespace

FramePackWriter::FramePackWriter(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  path_ = folder / unique_pack_name();
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  // A pack folder another client's gc removed, that this client still lists.
  for (StaleView view; fd_ < 0 && errno == ENOENT && view.wait();) {
    fs::create_directories(folder, ec);
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  }
  if (fd_ < 0) {
    const int error = errno;
    throw WriteError(fmt::format("{}: cannot create the frame pack: {}", path_.string(), errno_text()), error);
  }
  char header[kPackHeader];
  std::memcpy(header, kPackMagic, 8);
  std::memcpy(header + 8, &kPackFormat, 4);
  write_all_at(fd_, header, kPackHeader, 0, path_);
  end_ = kPackHeader;
}

FramePackWriter::~FramePackWriter() {
  if (fd_ >= 0) ::close(fd_);
}

PackedEntry FramePackWriter::append(std::string_view record) {
  uint64_t at;
  {
    // Only the space is reserved under the lock: the writes of parallel
    // frames go on side by side, each into its own range.
    std::lock_guard<std::mutex> lk(mu_);
    at = end_;
    end_ += record.size();
  }
  write_all_at(fd_, record.data(), record.size(), at, path_);
  return PackedEntry{path_, at, record.size()};
}

void FramePackWriter::sync() {
  if (::fdatasync(fd_) != 0) throw std::runtime_error(fmt::format("{}: sync failed: {}", path_.string(), errno_text()));
  if (named_durably_) return;
  // The new file's name, once: without it a power cut could lose the whole
  // pack though its bytes were synced.
  const int dir = ::open(path_.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) ::fsync(dir), ::close(dir);
  named_durably_ = true;
}

namespace {
// Reads up to n bytes at offset into buf (resized to what was read).
void read_at(int fd, uint64_t offset, size_t n, std::string& buf) {
  buf.resize(n);
  size_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd, buf.data() + got, n - got, off_t(offset + got));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += size_t(r);
  }
  buf.resize(got);
}

// The pack read forward through a window of at least 1 MiB: small records
// (a scalar frame's is ~100 bytes) cost no read each; one larger than the
// window gets a window of its own size.
class PackReader {
 public:
  PackReader(int fd, uint64_t size) : fd_(fd), size_(size) {}
  // Bytes [at, at + n) clipped to the file; valid until the next call.
  std::string_view view(uint64_t at, uint64_t n) {
    n = std::min(n, size_ - std::min(at, size_));
    if (at < start_ || at + n > start_ + window_.size()) {
      start_ = at;
      read_at(fd_, at, size_t(std::max<uint64_t>(n, std::min<uint64_t>(kWindow, size_ - at))), window_);
    }
    return std::string_view(window_).substr(size_t(at - start_), size_t(std::min<uint64_t>(n, window_.size() - (at - start_))));
  }

 private:
  static constexpr uint64_t kWindow = 1u << 20;
  int fd_;
  uint64_t size_, start_ = 0;
  std::string window_;
};
}  // namespace

uint64_t scan_pack(const fs::path& file, uint64_t from, const std::function<bool(const PackedRecord&)>& each) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return from;
  struct stat st;
  if (::fstat(fd, &st) != 0 || st.st_size < off_t(kPackHeader)) {
    ::close(fd);
    return from;
  }
  const uint64_t size = uint64_t(st.st_size);
  // Read through a window, not mapped whole: a pack of 480 animation meshes
  // mapped for its scan put its ~400 MiB in the run's resident set
  // (bench/animate_memory.sh: 1,109 MiB peak at 480 frames against 669 at
  // 48); read, memory is the window's or the largest record's.
  PackReader in(fd, size);
  const std::string_view head = in.view(0, kPackHeader);
  if (head.size() < kPackHeader || std::memcmp(head.data(), kPackMagic, 8) != 0 || std::memcmp(head.data() + 8, &kPackFormat, 4) != 0) {
    ::close(fd);
    PackedRecord r;
    r.at = PackedEntry{file, 0, size};
    r.fault = EntryFault::BadMagic;
    each(r);
    return from;
  }
  uint64_t pos = std::max<uint64_t>(from, kPackHeader);
  constexpr uint64_t kLongestHead = (1u << 20) + 24;  // prefix, the largest header, the payload length
  while (pos < size) {
    // The prefix first, then as much of the header as it says there is.
    std::string_view prefix = in.view(pos, 16);
    uint32_t hlen = 0;
    if (prefix.size() == 16) std::memcpy(&hlen, prefix.data() + 12, 4);
    const std::string_view record_head = in.view(pos, std::min<uint64_t>(uint64_t(hlen) + 24, kLongestHead));
    uint64_t length = 0;
    bool dead = false;
    const EntryFault extent = entry_extent(record_head, length, dead);
    // A record cut short (a crash, or a writer still at work): the whole
    // ones end here. Bytes that are no record's start (a hole a crashed
    // parallel writer left): nothing after them can be found either.
    if (extent != EntryFault::None || length > size - pos) break;
    if (dead) {
      pos += length;
      continue;
    }
    const std::string_view record = in.view(pos, length);
    if (record.size() < length) break;
    PackedRecord r;
    r.at = PackedEntry{file, pos, length};
    const DecodedEntry d = decode_entry(record);
    r.fault = d.fault;
    if (d.fault == EntryFault::None) r.header = d.header, r.payload = d.payload;
    else read_header_unchecked(record, r.header);  // what still tells which it was
    pos += length;
    if (!each(r)) break;
  }
  ::close(fd);
  return pos;
}

std::string read_packed(const PackedEntry& at) {
  const int fd = ::open(at.file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {};
  std::string bytes;
  read_at(fd, at.offset, size_t(at.length), bytes);
  ::close(fd);
  if (bytes.size() < at.length) return {};
  return bytes;
}

bool set_aside(const PackedEntry& at) {
  const int fd = ::open(at.file.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::pwrite(fd, set_aside_magic().data(), 8, off_t(at.offset)) == 8;
  ::close(fd);
  return ok;
}

}  // namespace furrow

#include "nodes/stages/learning/shared_memory_sum.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <linux/futex.h>
#include <signal.h>
#include <stdexcept>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace furrow {

namespace {
constexpr uint32_t kMagic = 0x46525331;  // "FRS1"
constexpr int kMaxRanks = 256;

// Whether process `pid` still runs (a killed child of rank 0's process is a
// zombie until reaped: alive to kill(pid, 0), dead here).
bool alive(pid_t pid) {
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string text;
  if (!std::getline(stat, text)) return false;
  const auto close = text.rfind(')');
  return close != std::string::npos && close + 2 < text.size() && text[close + 2] != 'Z' && text[close + 2] != 'X';
}

// Counters in the mapping, shared by processes (C++17 has no atomic_ref).
uint32_t load(const uint32_t* p) { return __atomic_load_n(p, __ATOMIC_ACQUIRE); }
void arrive(uint32_t* p) {
  __atomic_fetch_add(p, 1, __ATOMIC_ACQ_REL);
  ::syscall(SYS_futex, p, FUTEX_WAKE, INT32_MAX, nullptr, nullptr, 0);
}
}  // namespace

struct SharedMemorySum::Header {
  uint32_t magic;
  uint32_t ranks;
  uint64_t n, terms;
  int32_t pids[kMaxRanks];
  alignas(64) uint32_t written;  // ranks that wrote their slot, over all steps
  alignas(64) uint32_t summed;   // ranks that summed their part, over all steps
};

SharedMemorySum::SharedMemorySum(const std::filesystem::path& file, int rank, int ranks, size_t n, size_t terms, bool create,
                                 int timeout_seconds)
    : n_(n), terms_(terms), rank_(rank), ranks_(ranks), timeout_seconds_(timeout_seconds) {
  if (ranks < 1 || ranks > kMaxRanks || rank < 0 || rank >= ranks)
    throw std::invalid_argument(fmt::format("rank {} of {}: a shared-memory sum takes 1 .. {} ranks", rank, ranks, kMaxRanks));
  // Per buffer: every rank's slot and terms, then the result and its terms.
  const size_t per_buffer = (size_t(ranks) + 1) * (n * sizeof(float) + terms * sizeof(double));
  bytes_ = 4096 + 2 * per_buffer;
  const int fd = create ? ::open(file.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0600) : ::open(file.c_str(), O_RDWR);
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot open the ranks' shared memory: {}", file.string(), std::strerror(errno)));
  if (create && ::ftruncate(fd, off_t(bytes_)) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error(
        fmt::format("{}: cannot size the ranks' shared memory ({} bytes): {}", file.string(), bytes_, std::strerror(e)));
  }
  void* m = ::mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  if (m == MAP_FAILED)
    throw std::runtime_error(fmt::format("{}: cannot map the ranks' shared memory: {}", file.string(), std::strerror(errno)));
  base_ = static_cast<char*>(m);
  header_ = reinterpret_cast<Header*>(base_);
  if (create)
    header_->magic = kMagic, header_->ranks = uint32_t(ranks), header_->n = n, header_->terms = terms;
  else if (header_->magic != kMagic || header_->ranks != uint32_t(ranks) || header_->n != n || header_->terms != terms)
    throw std::runtime_error(fmt::format("{}: the ranks' shared memory was made for another training", file.string()));
  header_->pids[rank] = int32_t(::getpid());
}

SharedMemorySum::~SharedMemorySum() {
  if (base_) ::munmap(base_, bytes_);
}

char* SharedMemorySum::buffer(uint64_t step) const {
  const size_t per_buffer = (size_t(ranks_) + 1) * (n_ * sizeof(float) + terms_ * sizeof(double));
  return base_ + 4096 + (step % 2) * per_buffer;
}

float* SharedMemorySum::slot() { return reinterpret_cast<float*>(buffer(step_)) + size_t(rank_) * n_; }

void SharedMemorySum::wait_all(uint32_t* counter, uint32_t target) const {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const uint32_t seen = load(counter);
    if (int32_t(seen - target) >= 0) return;
    timespec tick{0, 100'000'000};  // 0.1 s, then the others' health is checked
    ::syscall(SYS_futex, counter, FUTEX_WAIT, seen, &tick, nullptr, 0);
    if (int32_t(load(counter) - target) >= 0) return;
    for (int r = 0; r < ranks_; ++r)
      if (r != rank_ && header_->pids[r] > 0 && !alive(header_->pids[r]))
        throw std::runtime_error(fmt::format("rank {} (pid {}) is gone: its share of the batch never came", r, header_->pids[r]));
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(timeout_seconds_))
      throw std::runtime_error(fmt::format("rank {} waited {} s for the others' gradients", rank_, timeout_seconds_));
  }
}

const float* SharedMemorySum::sum(std::vector<double>& terms) {
  if (terms.size() > terms_) throw std::invalid_argument("a shared-memory sum of more terms than it was made for");
  const size_t k = terms.size();  // the same on every rank, at most terms_
  char* b = buffer(step_);
  float* slots = reinterpret_cast<float*>(b);
  float* result = slots + size_t(ranks_) * n_;
  double* slot_terms = reinterpret_cast<double*>(result + n_);
  std::memcpy(slot_terms + size_t(rank_) * terms_, terms.data(), k * sizeof(double));
  const uint32_t target = uint32_t((step_ + 1) * uint64_t(ranks_));
  arrive(&header_->written);
  wait_all(&header_->written, target);
  for (size_t j = 0; j < k; ++j) {
    double s = slot_terms[j];
    for (int r = 1; r < ranks_; ++r) s += slot_terms[size_t(r) * terms_ + j];
    terms[j] = s;
  }
  // No vector (a few numbers only): every rank summed them itself, and one
  // wait is enough: a rank writes this buffer again two sums later, after
  // every rank has arrived at the next one, so after each has read this.
  if (n_ == 0) {
    ++step_;
    return result;
  }
  // This rank's part of every element, in rank order: the same bits whoever sums.
  const size_t lo = n_ * size_t(rank_) / size_t(ranks_), hi = n_ * size_t(rank_ + 1) / size_t(ranks_);
  for (size_t i = lo; i < hi; ++i) {
    float s = slots[i];
    for (int r = 1; r < ranks_; ++r) s += slots[size_t(r) * n_ + i];
    result[i] = s;
  }
  arrive(&header_->summed);
  wait_all(&header_->summed, target);
  ++step_;
  return result;
}

}  // namespace furrow

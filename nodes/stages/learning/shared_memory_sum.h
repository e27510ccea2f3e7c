#pragma once
// A sum over the ranks of one machine through shared memory (internal to
// the data-parallel training, no libtorch): what Gloo's TCP all-reduce does
// across machines, at memory speed. Measured here, 3.8 M gradients (the
// VAE at 128², batch 6, 2 ranks) took 32 ms a step through Gloo over
// loopback, 46% of the step; docs/cluster.md has the figures.
//
// Each rank writes its vector into its slot; rank r then sums part r of
// every slot, in rank order, into the result; each rank copies the whole
// result out. Every element is summed in the same order whoever sums it, so
// every rank gets the same bits. Two buffers, used alternately, let a fast
// rank write its next step while a slow one still reads this one's result.
// Ranks wait for each other on futexes in the mapping; a rank that waits
// checks that the others' processes are alive, so a killed rank fails the
// others at once instead of at the timeout.
//
//   SharedMemorySum sum(file, rank, ranks, n, terms, rank == 0, 600);  // rank 0 first, then the others
//   std::copy(mine, mine + n, sum.slot());
//   const float* all = sum.sum(terms);   // every rank's sum; terms summed in place
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <sys/types.h>
#include <vector>

namespace furrow {

class SharedMemorySum {
 public:
  // Maps `file` (rank 0 creates it, sized for `ranks` vectors of `n` floats
  // and `terms` doubles; the others open what rank 0 made). Throws naming the file.
  SharedMemorySum(const std::filesystem::path& file, int rank, int ranks, size_t n, size_t terms, bool create, int timeout_seconds);
  ~SharedMemorySum();
  SharedMemorySum(const SharedMemorySum&) = delete;
  SharedMemorySum& operator=(const SharedMemorySum&) = delete;

  // This rank's slot for the next sum: n floats to write its vector into.
  float* slot();
  // Waits for every rank's slot, sums them (and `terms`, in place: at most
  // the count it was made for, the same on every rank) and
  // gives the n sums, valid until the call after next. The ranks call it
  // equally often. Throws when a rank's process is gone or the timeout passes.
  const float* sum(std::vector<double>& terms);

 private:
  struct Header;
  void wait_all(uint32_t* counter, uint32_t target) const;
  char* buffer(uint64_t step) const;
  Header* header_ = nullptr;
  char* base_ = nullptr;
  size_t bytes_ = 0, n_ = 0, terms_ = 0;
  int rank_ = 0, ranks_ = 1, timeout_seconds_ = 600;
  uint64_t step_ = 0;
};

}  // namespace furrow

#pragma once
// A live run's claim on the cache entries it uses, so that `furrow cache gc`
// and `cache clear` in another shell never take one from under it.
//
// Each run (and each Slurm job or training rank of one) holds a lease file,
// <cache>/leases/<host>-<pid>-<n>.lease, locked (flock) for as long as its
// process lives, and appends to it the key of every entry before it first
// looks for, reads or writes it: a node's outputs, a sequence's frame list,
// a pack group, a work folder. gc and clear lock <cache>/leases/gate
// exclusively while they read the live leases and delete; a run appends
// under the same gate, shared. So an entry a run has found is in a lease gc
// reads, and one gc deletes was gone before the run looked (a miss, computed
// again: never an entry that vanishes after it was found). The kernel drops
// the lock when its process exits however it exits, so a lease nobody locks
// is stale and goes with the next gc.
//
//   RunLease lease(cache_root);        // for the run's lifetime
//   lease.hold(key);                   // before contains / load / store of key
//   LiveLeases live = read_live_leases(cache_root);   // gc, under the gate
//
// POSIX only; no engine dependency.
#include <filesystem>
#include <mutex>
#include <string>
#include <unordered_set>
#include <vector>

#include "graph/api/hash.h"

namespace furrow {

class RunLease {
 public:
  // Throws std::runtime_error naming the lease file when it cannot be made.
  explicit RunLease(const std::filesystem::path& cache_root);
  ~RunLease();  // the file goes; the lock with it
  RunLease(const RunLease&) = delete;
  RunLease& operator=(const RunLease&) = delete;

  // k is in this run's lease from now on (once per key; thread-safe). Waits
  // while a gc or clear deletes.
  void hold(const Key& k);
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path root_, file_;
  int fd_ = -1;
  std::mutex mu_;
  std::unordered_set<Key, KeyHash> held_;
};

// The leases of the runs alive now: their keys, and who holds them.
struct LiveLeases {
  std::unordered_set<Key, KeyHash> keys;
  std::vector<std::string> holders;  // "pid 4242 on node7 since 2026-12-25 07:30:00"
  std::unordered_set<long> pids;     // of every live run (tmp/ files carry their writer's pid)
};

// Reads every live lease; removes the stale ones (their process is gone).
// Call with the gate held exclusively (GcGate).
LiveLeases read_live_leases(const std::filesystem::path& cache_root);

// gc's and clear's side of the gate: held exclusively for its lifetime.
class GcGate {
 public:
  explicit GcGate(const std::filesystem::path& cache_root);
  ~GcGate();
  GcGate(const GcGate&) = delete;
  GcGate& operator=(const GcGate&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace furrow

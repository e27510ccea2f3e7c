#pragma once
// One process at a time computes a node of a shared cache: an exclusive
// advisory lock (flock) on <cache>/locks/<key>, held while the node runs.
// Two `furrow run`s on one --cache used to compute the same node at once
// and write into the same work folder (capture.synthesize's
// captures.partial), breaking both and, through a renamed half folder, every
// later run. The second now waits, then finds the first's entries and loads
// them. The kernel drops the lock when its holder exits however it exits
// (kill -9 included), so a crash never leaves a stale lock. Where flock
// does not reach across machines (sshfs; NFS without its lock manager) two
// may compute one key at once: each writes in its own AttemptFolder and
// publishes whole files and folders by rename, so that costs duplicate
// work, never a wrong entry (docs/cluster.md).
//
//   KeyLock held(cache.root() / "locks", key.hex(), [&] { return stopped(); });
//   if (outputs_cached(i)) ...   // another run finished it while we waited
//
// gc removes the lock files no process holds (remove_unheld_locks): a lock
// taken on a file that went meanwhile is dropped and taken again on the new
// one, so two runs never hold one key's lock on two files.
//
// POSIX only; no engine dependency beyond the Cancelled it throws.
#include <filesystem>
#include <functional>
#include <string>

namespace furrow {

class KeyLock {
 public:
  // Blocks until the lock is held, polling `cancelled` while it waits (a
  // Ctrl-C while another run holds it ends the wait: throws Cancelled).
  // Throws std::runtime_error naming the lock file when it cannot be made.
  KeyLock(const std::filesystem::path& folder, const std::string& name, const std::function<bool()>& cancelled);
  ~KeyLock();
  KeyLock(const KeyLock&) = delete;
  KeyLock& operator=(const KeyLock&) = delete;
  // Whether another process held it when we asked (we waited for it).
  bool waited() const { return waited_; }

 private:
  int fd_ = -1;
  bool waited_ = false;
};

// Removes the lock files in `folder` that no process holds now (each taken
// before it goes); gives how many went.
size_t remove_unheld_locks(const std::filesystem::path& folder);

}  // namespace furrow

#pragma once
// Content-addressed value store on disk plus a bounded in-memory layer.
//
// Layout under the cache root:
//   objects/ab/<key>.frc   one value per entry: header, payload, checksum
//   objects/ab/<key>.frc.data  for a value standing for files (a folder a
//                          node wrote): each file's path, size and hash
//   objects/packs/<node key>/<writer>.frp  a foreach node's frames, appended
//                          to one file per process (graph/store/frame_pack.h)
//   tmp/                   entries being written (renamed into objects/)
//   recipes/<id>.json      what each graph node was last computed from (for explain)
//   work/<node key>/       node working areas (checkpoints) that survive crashes
//   leases/                the live runs' claims on entries (graph/store/run_lease.h)
//   locks/<key>            one run at a time computes a key (graph/store/key_lock.h)
//   damaged/               what stood where an entry belongs and was not one (a
//                          folder, a link, a fifo): set aside for a look, recomputed
//
// Writes go to tmp/ then rename(2) into place, so a reader never sees half an
// entry and two processes writing the same key both succeed. A truncated or
// corrupt entry is reported, removed and treated as missing.
#include <chrono>
#include <filesystem>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "graph/api/hash.h"
#include "graph/api/types/sequence.h"
#include "graph/api/value.h"
#include "graph/store/cache_entry.h"
#include "graph/store/frame_pack.h"
#include "graph/store/pack_index.h"

namespace furrow {

// An entry found damaged and removed, to be recomputed: what run.json lists
// under "cache_repairs".
struct CacheRepair {
  Key key;
  std::string node_id;  // from the entry's header where it could be read
  std::string why;      // "checksum mismatch", "key mismatch", ...
};

// What gc or clear removed, and what it left because live runs hold it.
struct CacheSweep {
  size_t removed = 0, kept = 0, locks_removed = 0;
  uint64_t removed_bytes = 0, kept_bytes = 0;
  std::vector<std::string> holders;  // the live runs: "pid 4242 on node7 since ..."
};

class RunLease;

struct CacheEntryInfo {
  Key key;
  std::string type;
  std::string node_type, node_id;
  uint64_t bytes = 0;
  std::filesystem::file_time_type last_used;
  std::filesystem::path path;
};

// When a stored entry reaches the disk: before store() returns, or with the
// next DiskCache::sync() (a foreach node's frames: one sync for all of them
// instead of one each; a frame lost to a power cut before it fails its
// checksum and is recomputed, like any damaged entry).
enum class Durability { Now, AtNextSync };

// A cache folder that cannot be made or opened (a --cache that is a file,
// a folder not the user's): what the CLI calls a usage error, with the
// cache's advice.
struct CacheUnusable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class DiskCache {
 public:
  // Reports corrupt entries (warnings); may be empty.
  using WarnFn = std::function<void(const std::string&)>;

  explicit DiskCache(std::filesystem::path root, WarnFn warn = {});
  const std::filesystem::path& root() const { return root_; }

  // Cheap presence check: the entry exists and its header and size are intact.
  bool contains(const Key& k) const;
  // Full check without decoding the value: header, size, checksum and the
  // key it was stored under. A damaged entry is reported and removed.
  bool verify(const Key& k) const;
  // Loads and verifies an entry; nullptr if missing or corrupt.
  ValuePtr load(const Key& k) const;
  void store(const Key& k, const Value& v, const std::string& node_type, const std::string& node_id,
             Durability durability = Durability::Now) const;
  // Entries stored AtNextSync so far reach the disk (the filesystem's syncfs).
  void sync() const;
  // A foreach output: an entry listing its per-frame entries, so finished
  // frames are reused after an interruption and stored only once.
  // load() gives such an entry back as a sequence that refers to its frames
  // (see Sequence): they are read when a consumer asks for them.
  void store_frames(const Key& k, const std::string& elem_type, const std::vector<Key>& frames,
                    const std::string& node_type, const std::string& node_id, const std::vector<double>& times = {}) const;
  // A packed frame cannot go alone (its pack holds others): this process
  // forgets it, and its record goes when gc takes the pack.
  void remove(const Key& k) const;

  // A foreach node's frames, appended to packs of `group` (the node's key)
  // instead of a file each. open_pack starts this process's pack;
  // store_packed appends a frame to it (thread-safe; a value standing for
  // files is stored as its own entry, synced at the next sync(), and the
  // pack gets a marker). scan_packs reads what the group's packs hold that
  // this process has not seen (an interrupted run's frames, other Slurm
  // tasks' shares), checksums included; damaged records are reported and
  // left out. has_frame: the frame is in a scanned or written pack and
  // whole (a loose one: its entry verified); no probe of the disk for a
  // frame that is not.
  std::unique_ptr<FramePackWriter> open_pack(const Key& group) const;
  // Returns true when the frame went loose (the caller syncs those).
  bool store_packed(FramePackWriter& pack, const Key& group, const Key& k, const Value& v, const std::string& node_type,
                    const std::string& node_id) const;
  void scan_packs(const Key& group) const;
  bool has_frame(const Key& k) const;
  // This cache as the store of sequences that refer to its entries.
  std::shared_ptr<const FrameStore> frame_store() const;

  std::vector<CacheEntryInfo> list() const;
  // Folders nodes wrote (ComputeContext::work_dir), with their sizes.
  std::vector<CacheEntryInfo> work_folders() const;
  // Entries plus work folders, in bytes.
  uint64_t total_bytes() const;
  // Removes least-recently-used entries and work folders until they total at
  // most max_bytes, and the lock files no run holds. Entries a live run holds
  // (its lease) stay, whatever the size: the sweep says how many and whose.
  CacheSweep gc(uint64_t max_bytes) const;
  // Everything but what live runs hold (entries, their work folders and the
  // tmp/ files they are writing): the sweep says what stayed.
  CacheSweep clear() const;

  // From now on this cache's user is a run: every key it looks up, reads or
  // writes is held in a lease until the last copy of this DiskCache goes.
  void take_lease();

  // Every entry this cache (and the frame stores it handed out) found
  // damaged and removed so far, in the order found.
  std::vector<CacheRepair> repairs() const;

  std::filesystem::path work_dir(const Key& node_key) const;
  std::filesystem::path recipe_path(const std::string& recipe_id) const;
  std::filesystem::path entry_path(const Key& k) const;

 private:
  void write_entry(const Key& k, const std::string& type, uint32_t type_version, const std::string& payload,
                   const std::string& node_type, const std::string& node_id, Durability durability = Durability::Now) const;
  std::optional<CacheEntryInfo> read_header(const std::filesystem::path& p, EntryFault* fault) const;
  void warn(const std::string& m) const {
    if (warn_) warn_(m);
  }
  // Warns, records the repair and removes the entry.
  void discard(const Key& k, const std::string& node_id, const std::string& why) const;
  // An entry file this process cannot open: warns with what to do (read
  // access, a group cache), removes it where it may, and the caller
  // recomputes. False when `p` opens, or is gone (a network filesystem's
  // client may list a file another client removed).
  bool unreadable(const Key& k, const std::filesystem::path& p) const;
  // True when every frame a frame-list payload names verifies; every bad
  // one is discarded (not only the first), so one recompute repairs them all.
  bool frames_intact(const std::vector<Key>& frames) const;
  // Where an entry lists the files its value stands for (see store()).
  std::filesystem::path manifest_path(const Key& k) const;
  // "" when the files k's manifest lists are as written (or it has none),
  // else what is wrong; a changed file is removed.
  std::string data_damage(const Key& k) const;
  struct RepairLog {
    std::mutex mu;
    std::vector<CacheRepair> found;
  };
  std::filesystem::path pack_folder(const Key& group) const;
  // The run's lease on k (no-op without take_lease).
  void hold(const Key& k) const;
  // Entries the live runs hold: their keys, and a held frame list's frames and packs.
  std::unordered_set<Key, KeyHash> held_keys(const std::unordered_set<Key, KeyHash>& leased) const;
  // Moves what is not a regular file out of an entry's place into damaged/.
  bool set_aside(const std::filesystem::path& p) const;
  CacheSweep sweep(uint64_t max_bytes, bool everything) const;
  std::filesystem::path root_;
  std::shared_ptr<RunLease> lease_;
  WarnFn warn_;
  std::shared_ptr<RepairLog> repairs_ = std::make_shared<RepairLog>();
  std::shared_ptr<PackIndex> packs_ = std::make_shared<PackIndex>();
};

// Keeps recently used values in memory up to a byte budget (LRU).
class MemoryCache {
 public:
  explicit MemoryCache(uint64_t max_bytes) : max_(max_bytes) {}
  ValuePtr get(const Key& k);
  void put(const Key& k, const ValuePtr& v);
  uint64_t bytes() const;
  // The most it held at once this run, and its budget (--mem-limit).
  uint64_t peak_bytes() const;
  uint64_t limit() const { return max_; }
  uint64_t hits() const { return hits_; }

 private:
  struct Slot {
    ValuePtr value;
    uint64_t bytes;
    std::list<Key>::iterator pos;
  };
  mutable std::mutex mu_;
  uint64_t max_, used_ = 0, peak_ = 0, hits_ = 0;
  std::list<Key> lru_;  // front = most recent
  std::unordered_map<Key, Slot, KeyHash> map_;
};

// "2G", "512M", "100k" or plain bytes.
uint64_t parse_size(const std::string& s);
std::string format_size(uint64_t bytes);

// The cache root: --cache, else $FURROW_CACHE, else .furrow/cache.
std::filesystem::path default_cache_root(const std::string& flag);

}  // namespace furrow

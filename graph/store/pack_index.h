#pragma once
// Which frames the packs of a cache hold (graph/store/frame_pack.h), as one
// process has seen them: what it scanned of each pack and what it appended.
// DiskCache keeps one, shared by its copies (a sequence's frame store is one),
// so a pack is read once per process however many sequences refer to it.
//
//   PackIndex index;
//   index.scan(root / "objects" / "packs" / group.hex(), group, on_damaged);
//   if (auto slot = index.find(frame_key)) ... slot->at / slot->loose
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <vector>

#include "graph/store/frame_pack.h"
#include "graph/api/hash.h"

namespace furrow {

// A record's type when the frame itself is a loose entry (a value standing
// for files keeps its data manifest beside its own entry): the pack only
// says that the frame was stored, so a rerun finds it without a probe.
inline constexpr const char* kLooseFrameMarker = "furrow.loose-frame";

struct PackSlot {
  Key group;          // the pack folder's key (the foreach node's)
  bool loose = false; // the frame is its own entry file; `at` is its marker
  PackedEntry at;
};

class PackIndex {
 public:
  using DamagedFn = std::function<void(const Key& key, const std::string& node_id, const std::string& why)>;
  // Reads what was appended to the packs in `folder` since the last scan
  // (every record of a pack not seen before). Whole records enter the index
  // (a later record of a key replaces an earlier one); each damaged one is
  // passed to `damaged` once, with what its header still tells. Returns the
  // packs the folder holds.
  std::vector<std::filesystem::path> scan(const std::filesystem::path& folder, const Key& group, const DamagedFn& damaged);
  void insert(const Key& key, PackSlot slot);
  std::optional<PackSlot> find(const Key& key) const;
  void erase(const Key& key);
  // The groups holding any of `keys` (sorted, once each).
  std::vector<Key> groups_of(const std::vector<Key>& keys) const;
  void clear();

 private:
  std::mutex scan_mu_;
  mutable std::mutex mu_;
  std::unordered_map<Key, PackSlot, KeyHash> slots_;
  std::unordered_map<std::string, uint64_t> scanned_to_;  // pack path -> where its next scan starts
};

}  // namespace furrow

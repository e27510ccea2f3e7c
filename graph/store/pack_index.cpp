#include "graph/store/pack_index.h"

#include <algorithm>

namespace fs = std::filesystem;

namespace furrow {

std::vector<fs::path> PackIndex::scan(const fs::path& folder, const Key& group, const DamagedFn& damaged) {
  // One scan at a time (they are few: one per node or frame list read), so
  // no record is read twice; lookups go on meanwhile.
  std::lock_guard<std::mutex> scanning(scan_mu_);
  std::error_code ec;
  std::vector<fs::path> packs;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().extension() == ".frp") packs.push_back(e.path());
  std::sort(packs.begin(), packs.end());  // the same order in every process
  for (const fs::path& p : packs) {
    uint64_t from;
    {
      std::lock_guard<std::mutex> lk(mu_);
      from = scanned_to_[p.string()];
    }
    std::vector<std::pair<Key, PackSlot>> found;
    const uint64_t to = scan_pack(p, from, [&](const PackedRecord& r) {
      if (r.fault == EntryFault::None) {
        found.emplace_back(r.header.key, PackSlot{group, r.header.type == kLooseFrameMarker, r.at});
      } else if (damaged) {
        damaged(r.header.key, r.header.node_id, std::string(describe(r.fault)) + " in " + p.filename().string());
        if (r.fault != EntryFault::BadMagic) set_aside(r.at);  // reported once; its frame is recomputed elsewhere
      }
      return true;
    });
    std::lock_guard<std::mutex> lk(mu_);
    scanned_to_[p.string()] = to;
    for (auto& [k, slot] : found) slots_[k] = std::move(slot);
  }
  return packs;
}

void PackIndex::insert(const Key& key, PackSlot slot) {
  std::lock_guard<std::mutex> lk(mu_);
  slots_[key] = std::move(slot);
}

std::optional<PackSlot> PackIndex::find(const Key& key) const {
  std::lock_guard<std::mutex> lk(mu_);
  auto it = slots_.find(key);
  if (it == slots_.end()) return std::nullopt;
  return it->second;
}

void PackIndex::erase(const Key& key) {
  std::lock_guard<std::mutex> lk(mu_);
  slots_.erase(key);
}

std::vector<Key> PackIndex::groups_of(const std::vector<Key>& keys) const {
  std::vector<Key> groups;
  {
    std::lock_guard<std::mutex> lk(mu_);
    for (const Key& k : keys)
      if (auto it = slots_.find(k); it != slots_.end()) groups.push_back(it->second.group);
  }
  std::sort(groups.begin(), groups.end());
  groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
  return groups;
}

void PackIndex::clear() {
  std::lock_guard<std::mutex> lk(mu_);
  slots_.clear();
  scanned_to_.clear();
}

}  // namespace furrow

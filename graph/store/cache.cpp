#include "graph/store/cache.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <unistd.h>

#include "base/io/atomic_file.h"
#include "base/io/attempt_folder.h"
#include "graph/api/binary_io.h"
#include "graph/api/registry.h"
#include "graph/api/types/sequence.h"
#include "graph/store/cache_entry.h"
#include "graph/store/group_cache.h"
#include "graph/store/key_lock.h"
#include "graph/store/run_lease.h"

namespace fs = std::filesystem;

namespace furrow {

namespace {
constexpr const char* kFramesType = "furrow.frames";
constexpr uint32_t kFramesVersion = 3;  // 1: no frame times; 2: no pack folders

// A frame list's payload (store_frames): its frames, their times and the packs holding any.
struct FrameListing {
  std::string elem;
  std::vector<Key> frames;
  std::vector<double> times;
  std::vector<Key> groups;
};
FrameListing read_frame_listing(BinaryReader& pr, uint32_t version) {
  FrameListing l;
  l.elem = pr.str();
  const uint64_t n = pr.u64();
  if (n > pr.remaining() / 16) throw CorruptData("frame count");
  l.frames.resize(n);
  for (auto& fk : l.frames) fk.hi = pr.u64(), fk.lo = pr.u64();
  if (version >= 2) l.times = pr.pod_vector<double>();
  if (!l.times.empty() && l.times.size() != n) throw CorruptData("frame times disagree");
  if (version >= 3) {
    const uint64_t groups = pr.u64();
    if (groups > pr.remaining() / 16) throw CorruptData("pack count");
    l.groups.resize(groups);
    for (auto& g : l.groups) g.hi = pr.u64(), g.lo = pr.u64();
  }
  return l;
}

// Empty for anything but a plain file: a fifo where an entry belongs would
// block the open, a link could point anywhere (both are set aside).
std::string read_all(const fs::path& p) {
  std::error_code ec;
  if (fs::symlink_status(p, ec).type() != fs::file_type::regular) return {};
  std::ifstream in(p, std::ios::binary);
  if (!in) return {};
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
}  // namespace

namespace {
// Marks a file as just used, for gc's least-recently-used order. A file that
// cannot be touched (a read-only cache) is still read: gc may take it sooner,
// which costs a recompute, never a wrong result.
void touch(const fs::path& p) {
  std::error_code ec;
  fs::last_write_time(p, fs::file_time_type::clock::now(), ec);
}

// A failed write to the cache at `root` as the user meets it: what it means
// and what to do, the failure's own message inside.
std::string cache_advice(const WriteError& e, const fs::path& root) {
  const std::string r = root.string();
  if (e.error == ENOSPC || e.error == EDQUOT)
    return fmt::format(
        "the cache {} is full ({}): free space on its filesystem (`furrow cache gc --max-size SIZE "
        "--cache {}` removes the least recently used entries) or give --cache a folder on a "
        "larger disk, then run the same command again: what finished stays cached",
        r, e.what(), r);
  if (e.error == EACCES || e.error == EPERM || e.error == EROFS)
    return fmt::format(
        "the cache {} is not writable here ({}): give --cache a folder you can write, or ask "
        "its owner for write access",
        r, e.what());
  if (e.error == ENOTDIR || e.error == EEXIST)
    return fmt::format("the cache {} cannot be a folder there ({}): give --cache a folder, or a path that does not exist yet", r, e.what());
  return fmt::format("the cache {}: {}", r, e.what());
}

[[noreturn]] void throw_for_cache(const WriteError& e, const fs::path& root) { throw std::runtime_error(cache_advice(e, root)); }
}  // namespace

// The root is made absolute: paths into it (a work folder a Path value names,
// a data manifest's files) then mean the same from any working folder.
DiskCache::DiskCache(fs::path root, WarnFn warn) : root_(fs::absolute(root).lexically_normal()), warn_(std::move(warn)) {
  share_files_with_group(root_);  // a group's cache: what this process writes, the group may write too
  try {
    for (const char* sub : {"objects", "tmp", "recipes", "work"}) fs::create_directories(root_ / sub);
  } catch (const fs::filesystem_error& e) {  // a folder not ours, a full or read-only disk: the cache's advice
    throw CacheUnusable(
        cache_advice(WriteError(fmt::format("cannot make {}: {}", e.path1().string(), e.code().message()), e.code().value()), root_));
  }
}

fs::path DiskCache::entry_path(const Key& k) const {
  auto hex = k.hex();
  return root_ / "objects" / hex.substr(0, 2) / (hex + ".frc");
}

fs::path DiskCache::work_dir(const Key& node_key) const {
  hold(node_key);  // a node's folder: gc leaves it while the node's run lives
  return root_ / "work" / node_key.hex();
}

void DiskCache::take_lease() {
  if (!lease_) lease_ = std::make_shared<RunLease>(root_);
}

void DiskCache::hold(const Key& k) const {
  if (lease_) lease_->hold(k);
}

bool DiskCache::set_aside(const fs::path& p) const {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(p, ec);
  if (ec || st.type() == fs::file_type::not_found || st.type() == fs::file_type::regular) return false;
  const fs::path aside = root_ / "damaged" / fmt::format("{}.{}", p.filename().string(), unique_attempt_name());
  fs::create_directories(aside.parent_path(), ec);
  fs::rename(p, aside, ec);
  if (ec) {
    throw std::runtime_error(
        fmt::format("{} is not a cache entry (a folder, link or other non-file) and cannot be moved aside "
                    "to {}: {}; remove it and run again",
                    p.string(), aside.string(), ec.message()));
  }
  warn(
      fmt::format("{} was not a cache entry (a folder, link or other non-file where one belongs); set aside as {}, the entry "
                  "will be recomputed",
                  p.string(), aside.string()));
  return true;
}

fs::path DiskCache::recipe_path(const std::string& recipe_id) const { return root_ / "recipes" / (recipe_id + ".json"); }

namespace {
// An entry's file, synced now or left to the next DiskCache::sync();
// nothing of a failed one is left behind (write_file_atomic).
void write_cache_file(const fs::path& path, const std::string& bytes, const fs::path& tmp_dir, Durability durability) {
  try {
    if (durability == Durability::Now)
      write_file_atomic(path, bytes, tmp_dir);
    else
      write_file_atomic_unsynced(path, bytes, tmp_dir);
  } catch (const WriteError& e) {
    throw_for_cache(e, tmp_dir.parent_path());
  }
}
}  // namespace

namespace {
// An entry's header, written now.
EntryHeader header_for(const Key& k, const std::string& type, uint32_t type_version, const std::string& node_type,
                       const std::string& node_id) {
  EntryHeader h;
  h.key = k, h.type = type, h.type_version = type_version, h.node_type = node_type, h.node_id = node_id;
  h.written = std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  return h;
}
}  // namespace

void DiskCache::write_entry(const Key& k, const std::string& type, uint32_t type_version, const std::string& payload,
                            const std::string& node_type, const std::string& node_id, Durability durability) const {
  write_cache_file(entry_path(k), encode_entry(header_for(k, type, type_version, node_type, node_id), payload), root_ / "tmp",
                   durability);
}

void DiskCache::sync() const { sync_filesystem(root_ / "objects"); }

namespace {
// The files a value's data is (a file, or every file under a folder), each
// with its size and content hash: an entry's data manifest.
struct DataFile {
  std::string path;
  uint64_t size = 0;
  Key content;
};

std::vector<DataFile> data_files(const std::vector<fs::path>& data) {
  std::vector<DataFile> out;
  auto add = [&](const fs::path& f) {
    std::error_code ec;
    DataFile d;
    d.path = f.string();
    d.size = fs::file_size(f, ec);
    Hasher h;
    h.add_file_content(f);
    d.content = h.digest();
    out.push_back(std::move(d));
  };
  for (const fs::path& p : data) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) add(p);
    else if (fs::is_directory(p, ec)) {
      std::vector<fs::path> files;
      for (auto& e : fs::recursive_directory_iterator(p, ec))
        if (e.is_regular_file(ec)) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (auto& f : files) add(f);
    }
  }
  return out;
}

std::string encode_manifest(const std::vector<DataFile>& files) {
  BinaryWriter w;
  w.u64(files.size());
  for (auto& f : files) {
    w.str(f.path);
    w.u64(f.size);
    w.u64(f.content.hi);
    w.u64(f.content.lo);
  }
  std::string body = w.take();
  const uint64_t sum = checksum64(body.data(), body.size());
  body.append(reinterpret_cast<const char*>(&sum), 8);
  return body;
}

// nullopt when the manifest itself is damaged.
std::optional<std::vector<DataFile>> decode_manifest(const std::string& all) {
  if (all.size() < 16) return std::nullopt;
  uint64_t sum;
  std::memcpy(&sum, all.data() + all.size() - 8, 8);
  if (checksum64(all.data(), all.size() - 8) != sum) return std::nullopt;
  try {
    BinaryReader r(std::string_view(all).substr(0, all.size() - 8));
    const uint64_t n = r.u64();
    if (n > r.remaining() / 32) return std::nullopt;
    std::vector<DataFile> files(n);
    for (auto& f : files) {
      f.path = r.str();
      f.size = r.u64();
      f.content.hi = r.u64();
      f.content.lo = r.u64();
    }
    return files;
  } catch (const CorruptData&) {
    return std::nullopt;
  }
}
}  // namespace

fs::path DiskCache::manifest_path(const Key& k) const { return entry_path(k).string() + ".data"; }

void DiskCache::store(const Key& k, const Value& v, const std::string& node_type, const std::string& node_id,
                      Durability durability) const {
  hold(k);
  set_aside(entry_path(k));  // a folder where the entry goes would fail the rename
  // Data a value stands for (files a node wrote in its work folder) is
  // verified like the entry itself: its manifest goes first, so an entry is
  // never without one.
  if (const auto data = v.referenced_data(); !data.empty())
    write_cache_file(manifest_path(k), encode_manifest(data_files(data)), root_ / "tmp", durability);
  BinaryWriter w;
  v.serialize(w);
  write_entry(k, v.type_name(), Registry::global().value_type_version(v.type_name()), w.data(), node_type, node_id, durability);
}

void DiskCache::store_frames(const Key& k, const std::string& elem_type, const std::vector<Key>& frames,
                             const std::string& node_type, const std::string& node_id, const std::vector<double>& times) const {
  hold(k);
  set_aside(entry_path(k));
  BinaryWriter w;
  w.str(elem_type);
  w.u64(frames.size());
  for (auto& f : frames) { w.u64(f.hi); w.u64(f.lo); }
  w.pod_vector(times);
  // The pack folders holding any of them: what a reader scans first.
  const std::vector<Key> groups = packs_->groups_of(frames);
  w.u64(groups.size());
  for (auto& g : groups) { w.u64(g.hi); w.u64(g.lo); }
  write_entry(k, kFramesType, kFramesVersion, w.data(), node_type, node_id);
}

fs::path DiskCache::pack_folder(const Key& group) const { return root_ / "objects" / "packs" / group.hex(); }

std::unique_ptr<FramePackWriter> DiskCache::open_pack(const Key& group) const {
  hold(group);
  try {
    return std::make_unique<FramePackWriter>(pack_folder(group));
  } catch (const WriteError& e) {
    throw_for_cache(e, root_);
  }
}

bool DiskCache::store_packed(FramePackWriter& pack, const Key& group, const Key& k, const Value& v, const std::string& node_type,
                             const std::string& node_id) const {
  const bool loose = !v.referenced_data().empty();
  std::string record;
  if (loose) {
    store(k, v, node_type, node_id, Durability::AtNextSync);
    record = encode_entry(header_for(k, kLooseFrameMarker, 0, node_type, node_id), {});
  } else {
    BinaryWriter w;
    v.serialize(w);
    record = encode_entry(header_for(k, v.type_name(), Registry::global().value_type_version(v.type_name()), node_type, node_id), w.data());
  }
  try {
    packs_->insert(k, PackSlot{group, loose, pack.append(record)});
  } catch (const WriteError& e) {
    throw_for_cache(e, root_);
  }
  return loose;
}

void DiskCache::scan_packs(const Key& group) const {
  hold(group);
  const std::vector<fs::path> packs = packs_->scan(pack_folder(group), group, [&](const Key& k, const std::string& node_id, const std::string& why) {
    warn(fmt::format("cache entry {}{} is corrupt ({}); it will be recomputed", k.empty() ? "?" : k.short_hex(),
                     node_id.empty() ? "" : " of " + node_id, why));
    std::lock_guard<std::mutex> lk(repairs_->mu);
    repairs_->found.push_back(CacheRepair{k, node_id, why});
  });
  for (const fs::path& p : packs) touch(p);  // read: gc keeps them (its order is last use)
}

bool DiskCache::has_frame(const Key& k) const {
  const auto slot = packs_->find(k);
  if (!slot) return false;
  return !slot->loose || verify(k);
}

namespace {
// The cache as the store of a sequence's referenced frames. It outlives the
// run that read the sequence (a value may), so it keeps its own DiskCache on
// the same root; a frame that is gone by the time it is asked for cannot be
// recomputed from here, so it is an error that says which and where.
class CacheFrameStore final : public FrameStore {
 public:
  explicit CacheFrameStore(DiskCache cache) : cache_(std::move(cache)) {}
  ValuePtr load_frame(const Key& k) const override {
    if (auto v = cache_.load(k)) return v;
    throw std::runtime_error(fmt::format("frame entry {} is gone from the cache {} (removed or corrupt since the sequence was "
                                         "read); run the graph again to recompute it",
                                         k.short_hex(), cache_.root().string()));
  }
  const fs::path& root() const override { return cache_.root(); }

 private:
  DiskCache cache_;
};
}  // namespace

std::shared_ptr<const FrameStore> DiskCache::frame_store() const {
  // Its repairs go to this cache's log; it does not warn, as it may outlive
  // the run (and the reporter) whose warnings this cache prints.
  DiskCache quiet = *this;
  quiet.warn_ = {};
  return std::make_shared<CacheFrameStore>(std::move(quiet));
}

void DiskCache::discard(const Key& k, const std::string& node_id, const std::string& why) const {
  warn(fmt::format("cache entry {}{} is corrupt ({}); it will be recomputed", k.short_hex(),
                   node_id.empty() ? "" : " of " + node_id, why));
  {
    std::lock_guard<std::mutex> lk(repairs_->mu);
    repairs_->found.push_back(CacheRepair{k, node_id, why});
  }
  remove(k);
}

bool DiskCache::unreadable(const Key& k, const fs::path& p) const {
  errno = 0;
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) return ::close(fd), false;
  if (errno == ENOENT) return false;  // gone: a miss, recomputed without a word
  warn(
      fmt::format("cache entry {} cannot be read here ({}: {}); it will be recomputed. A cache several users share wants "
                  "`furrow cache init --group G --cache {}` (by its owner); else ask its owner for read access",
                  k.short_hex(), p.string(), std::strerror(errno), root_.string()));
  remove(k);
  return true;
}

std::vector<CacheRepair> DiskCache::repairs() const {
  std::lock_guard<std::mutex> lk(repairs_->mu);
  return repairs_->found;
}

std::optional<CacheEntryInfo> DiskCache::read_header(const fs::path& p, EntryFault* fault) const {
  const EntryPeek peek = peek_entry(p);
  if (fault) *fault = peek.fault;
  if (peek.fault != EntryFault::None) return std::nullopt;
  CacheEntryInfo info;
  info.key = peek.header.key;
  info.type = peek.header.type;
  info.node_type = peek.header.node_type;
  info.node_id = peek.header.node_id;
  info.bytes = peek.file_size;
  info.path = p;
  std::error_code ec;
  info.last_used = fs::last_write_time(p, ec);
  return info;
}

bool DiskCache::contains(const Key& k) const {
  if (auto slot = packs_->find(k); slot && !slot->loose) return true;  // checked when scanned or written
  hold(k);
  EntryFault fault;
  auto info = read_header(entry_path(k), &fault);
  if (!info) {
    if (set_aside(entry_path(k))) return false;
    if (fault == EntryFault::Unreadable) {  // closed to this user (said so), or gone since this client listed it
      unreadable(k, entry_path(k));
      return false;
    }
    if (fault != EntryFault::Missing) discard(k, "", describe(fault));
    return false;
  }
  // A file under another key's name (copied, swapped, a header byte flipped)
  // is as wrong as a bad checksum, and says so.
  if (info->key != k) {
    discard(k, info->node_id, "stored under another key, " + info->key.short_hex());
    return false;
  }
  return true;
}

bool DiskCache::verify(const Key& k) const {
  if (auto slot = packs_->find(k); slot && !slot->loose) return true;  // checked when scanned or written
  hold(k);
  const std::string all = read_all(entry_path(k));
  if (all.empty()) {
    if (set_aside(entry_path(k)) || unreadable(k, entry_path(k))) return false;
    std::error_code ec;
    // A file of no bytes is damage; one this client still lists but that is
    // gone (removed on another client of a network filesystem) is not.
    if (fs::file_size(entry_path(k), ec) == 0 && !ec) discard(k, "", "empty");
    return false;
  }
  const DecodedEntry entry = decode_entry(all);
  if (entry.fault != EntryFault::None) {
    discard(k, "", describe(entry.fault));
    return false;
  }
  if (entry.header.key != k) {
    discard(k, entry.header.node_id, "stored under another key, " + entry.header.key.short_hex());
    return false;
  }
  return true;
}

bool DiskCache::frames_intact(const std::vector<Key>& frames) const {
  // Packed frames are checked when their pack is scanned; the others here.
  bool all = true;
  for (const Key& f : frames) all = verify(f) && all;  // no short cut: every bad frame goes now
  return all;
}

void DiskCache::remove(const Key& k) const {
  packs_->erase(k);
  for (const fs::path& p : {entry_path(k), manifest_path(k)}) {
    if (set_aside(p)) continue;
    std::error_code ec;
    fs::remove(p, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw std::runtime_error(fmt::format("cannot remove the damaged cache entry {}: {}", p.string(), ec.message()));
  }
}

std::string DiskCache::data_damage(const Key& k) const {
  const std::string all = read_all(manifest_path(k));
  if (all.empty()) return {};  // written before manifests: only its presence is checked
  const auto files = decode_manifest(all);
  if (!files) return "its data manifest is damaged";
  for (const DataFile& f : *files) {
    std::error_code ec;
    const uint64_t size = fs::file_size(f.path, ec);
    if (ec) return f.path + " is gone";
    Hasher h;
    bool same = size == f.size;
    try {
      same = same && h.add_file_content(f.path).digest() == f.content;
    } catch (const std::exception&) {
      return f.path + " cannot be read";
    }
    if (!same) {
      // The node rewrites its folder when it runs again; a damaged file
      // left there could be taken for finished work by one that resumes.
      fs::remove(f.path, ec);
      return f.path + " changed since it was written";
    }
  }
  return {};
}

namespace {
// The node key a path inside the cache's work/ lies under (work/<key>/...).
std::optional<Key> work_folder_key(const fs::path& data, const fs::path& work) {
  const fs::path rel = fs::absolute(data).lexically_normal().lexically_relative(fs::absolute(work).lexically_normal());
  if (rel.empty() || *rel.begin() == "..") return std::nullopt;
  try {
    return Key::from_hex(rel.begin()->string());
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

}  // namespace

ValuePtr DiskCache::load(const Key& k) const {
  hold(k);
  fs::path p = entry_path(k);
  std::string all;
  const auto slot = packs_->find(k);
  if (slot && !slot->loose) {
    // Checked below as a file's bytes are: checksum, key, payload.
    all = read_packed(slot->at);
    if (all.empty()) {
      discard(k, "", slot->at.file.filename().string() + " is gone or shorter");
      return nullptr;
    }
    p = slot->at.file;
  } else {
    all = read_all(p);
  }
  if (all.empty()) {
    if (!set_aside(p)) unreadable(k, p);
    return nullptr;
  }
  const DecodedEntry entry = decode_entry(all);
  auto corrupt = [&](const std::string& why) -> ValuePtr {
    discard(k, entry.fault == EntryFault::None ? entry.header.node_id : "", why);
    return nullptr;
  };
  if (entry.fault != EntryFault::None) return corrupt(describe(entry.fault));
  // A file moved or copied to another key's name.
  if (entry.header.key != k) return corrupt("stored under another key, " + entry.header.key.short_hex());
  const std::string& type = entry.header.type;
  const uint32_t version = entry.header.type_version;
  try {
    BinaryReader pr(entry.payload);
    ValuePtr v;
    if (type == kFramesType) {
      // Frames stay on disk until a consumer asks for one; their entries are
      // verified here (checksums too) so that a missing or damaged frame
      // makes the sequence a miss, recomputed now with every other bad
      // frame, rather than an error halfway through a consumer.
      FrameListing listing = read_frame_listing(pr, version);
      for (const Key& group : listing.groups) scan_packs(group);
      if (!pr.at_end()) return corrupt("trailing bytes");
      if (!frames_intact(listing.frames)) {  // the list itself is sound: it goes quietly, to be rewritten
        remove(k);
        return nullptr;
      }
      v = Sequence::referencing(listing.elem, listing.frames, frame_store(), std::move(listing.times));
    } else {
      v = Registry::global().deserialize(type, version, pr);
      if (!pr.at_end()) return corrupt("trailing bytes");
      if (const std::string damage = data_damage(k); !damage.empty()) return corrupt(damage);
      for (const auto& data : v->referenced_data()) {
        std::error_code ec;
        if (!fs::exists(data, ec)) {
          warn(fmt::format("cache entry {} names {}, which is gone; it will be recomputed", k.short_hex(), data.string()));
          remove(k);
          return nullptr;
        }
        if (const auto folder = work_folder_key(data, root_ / "work")) {  // in use: gc keeps it
          touch(data);
          hold(*folder);
        }
      }
    }
    if (!slot || slot->loose) touch(p);  // last use, for gc (a pack: when scanned)
    return v;
  } catch (const CorruptData& e) {
    return corrupt(e.what());
  }
}

namespace {
// A pack as one entry of `furrow cache ls` and gc: its folder's key, the
// node its first record names.
CacheEntryInfo pack_info(const fs::path& pack) {
  CacheEntryInfo info;
  info.type = "furrow.frame-pack";
  info.path = pack;
  std::error_code ec;
  info.bytes = fs::file_size(pack, ec);
  info.last_used = fs::last_write_time(pack, ec);
  try {
    info.key = Key::from_hex(pack.parent_path().filename().string());
  } catch (const std::invalid_argument&) {
  }
  scan_pack(pack, 0, [&](const PackedRecord& r) {
    if (r.fault == EntryFault::None) info.node_type = r.header.node_type, info.node_id = r.header.node_id;
    return false;
  });
  return info;
}
}  // namespace

std::vector<CacheEntryInfo> DiskCache::list() const {
  std::vector<CacheEntryInfo> out;
  std::error_code ec;
  for (auto& e : fs::recursive_directory_iterator(root_ / "objects", ec)) {
    if (e.is_regular_file() && e.path().extension() == ".frp") {
      out.push_back(pack_info(e.path()));
      continue;
    }
    if (!e.is_regular_file() || e.path().extension() != ".frc") continue;
    EntryFault fault;
    if (auto info = read_header(e.path(), &fault)) out.push_back(*info);
    else {
      CacheEntryInfo bad;
      bad.type = std::string("(corrupt: ") + describe(fault) + ")";
      bad.path = e.path();
      bad.bytes = fs::file_size(e.path(), ec);
      bad.last_used = fs::last_write_time(e.path(), ec);
      out.push_back(bad);
    }
  }
  return out;
}

std::vector<CacheEntryInfo> DiskCache::work_folders() const {
  std::vector<CacheEntryInfo> out;
  std::error_code ec;
  for (auto& e : fs::directory_iterator(root_ / "work", ec)) {
    if (!e.is_directory()) continue;
    CacheEntryInfo w;
    w.type = "(work folder)";
    w.path = e.path();
    try {
      w.key = Key::from_hex(e.path().filename().string());  // its node's: what a lease holds
    } catch (const std::invalid_argument&) {
    }
    w.last_used = fs::last_write_time(e.path(), ec);
    for (auto& f : fs::recursive_directory_iterator(e.path(), ec))
      if (f.is_regular_file(ec)) w.bytes += f.file_size(ec);
    out.push_back(w);
  }
  return out;
}

uint64_t DiskCache::total_bytes() const {
  uint64_t n = 0;
  for (auto& e : list()) n += e.bytes;
  for (auto& e : work_folders()) n += e.bytes;
  return n;
}

std::unordered_set<Key, KeyHash> DiskCache::held_keys(const std::unordered_set<Key, KeyHash>& leased) const {
  std::unordered_set<Key, KeyHash> held = leased;
  for (const Key& k : leased) {  // a frame list holds its frames and their packs
    if (const EntryPeek peek = peek_entry(entry_path(k)); peek.fault != EntryFault::None || peek.header.type != kFramesType) continue;
    const std::string all = read_all(entry_path(k));  // a few keys; a model's megabytes are never read
    if (all.empty()) continue;
    const DecodedEntry entry = decode_entry(all);
    if (entry.fault != EntryFault::None || entry.header.type != kFramesType) continue;
    try {
      BinaryReader r(entry.payload);
      const FrameListing listing = read_frame_listing(r, entry.header.type_version);
      held.insert(listing.frames.begin(), listing.frames.end());
      held.insert(listing.groups.begin(), listing.groups.end());
    } catch (const CorruptData&) {  // a damaged list: its frames are found again when it is recomputed
    }
  }
  return held;
}

namespace {
// The writer's pid in a tmp/ file's name (NAME.tmp.PID.N), or -1.
long tmp_writer(const fs::path& p) {
  const std::string name = p.filename().string();
  const auto at = name.rfind(".tmp.");
  return at == std::string::npos ? -1 : std::atol(name.c_str() + at + 5);
}
}  // namespace

CacheSweep DiskCache::sweep(uint64_t max_bytes, bool everything) const {
  GcGate gate(root_);  // runs wait to hold a new key meanwhile
  const LiveLeases live = read_live_leases(root_);
  const auto held = held_keys(live.keys);
  CacheSweep out;
  out.holders = live.holders;
  // Entries and the folders nodes wrote compete on last use alike; an entry
  // whose folder goes is recomputed when next needed (see referenced_data).
  auto entries = list();
  for (auto& w : work_folders()) entries.push_back(std::move(w));
  std::sort(entries.begin(), entries.end(), [](auto& a, auto& b) { return a.last_used < b.last_used; });
  uint64_t total = 0;
  for (auto& e : entries) total += e.bytes;
  std::error_code ec;
  for (auto& e : entries) {
    if (total <= max_bytes) break;
    if (!e.key.empty() && held.count(e.key)) {
      ++out.kept, out.kept_bytes += e.bytes;
      continue;
    }
    if (e.path.extension() == ".frc") fs::remove(e.path.string() + ".data", ec);  // its data manifest, if any
    if (fs::remove_all(e.path, ec) > 0) total -= e.bytes, ++out.removed, out.removed_bytes += e.bytes;
  }
  if (everything) {
    for (auto sub : {"recipes", "damaged"})
      for (auto& f : fs::directory_iterator(root_ / sub, ec)) fs::remove_all(f.path(), ec);
    for (auto& f : fs::directory_iterator(root_ / "tmp", ec))
      if (!live.pids.count(tmp_writer(f.path()))) fs::remove_all(f.path(), ec);  // a live run's write in flight stays
  }
  out.locks_removed = remove_unheld_locks(root_ / "locks");
  return out;
}

CacheSweep DiskCache::gc(uint64_t max_bytes) const { return sweep(max_bytes, false); }

CacheSweep DiskCache::clear() const {
  packs_->clear();
  return sweep(0, true);
}

ValuePtr MemoryCache::get(const Key& k) {
  std::lock_guard<std::mutex> lk(mu_);
  auto it = map_.find(k);
  if (it == map_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.pos);
  ++hits_;
  return it->second.value;
}

void MemoryCache::put(const Key& k, const ValuePtr& v) {
  uint64_t b = v->byte_size();
  std::lock_guard<std::mutex> lk(mu_);
  if (b > max_) return;
  if (auto it = map_.find(k); it != map_.end()) {
    lru_.splice(lru_.begin(), lru_, it->second.pos);
    return;
  }
  lru_.push_front(k);
  map_[k] = Slot{v, b, lru_.begin()};
  used_ += b;
  while (used_ > max_ && !lru_.empty()) {
    auto last = lru_.back();
    used_ -= map_[last].bytes;
    map_.erase(last);
    lru_.pop_back();
  }
  peak_ = std::max(peak_, used_);  // after eviction: what it went on holding
}

uint64_t MemoryCache::peak_bytes() const {
  std::lock_guard<std::mutex> lk(mu_);
  return peak_;
}

uint64_t MemoryCache::bytes() const {
  std::lock_guard<std::mutex> lk(mu_);
  return used_;
}

uint64_t parse_size(const std::string& s) {
  if (s.empty()) throw std::invalid_argument("empty size");
  size_t pos = 0;
  double v = std::stod(s, &pos);
  std::string unit = s.substr(pos);
  std::transform(unit.begin(), unit.end(), unit.begin(), ::tolower);
  if (!unit.empty() && unit.back() == 'b') unit.pop_back();
  if (!unit.empty() && unit.back() == 'i') unit.pop_back();
  double mult = unit.empty() ? 1 : unit == "k" ? 1024.0 : unit == "m" ? 1024.0 * 1024 : unit == "g" ? 1024.0 * 1024 * 1024
              : unit == "t" ? 1024.0 * 1024 * 1024 * 1024 : -1;
  if (mult < 0 || v < 0) throw std::invalid_argument("bad size '" + s + "' (use e.g. 500M, 2G)");
  return uint64_t(v * mult);
}

std::string format_size(uint64_t b) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double v = double(b);
  int u = 0;
  while (v >= 1024 && u < 4) { v /= 1024; ++u; }
  return u == 0 ? fmt::format("{} B", b) : fmt::format("{:.1f} {}", v, units[u]);
}

fs::path default_cache_root(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* e = std::getenv("FURROW_CACHE"); e && *e) return e;
  return ".furrow/cache";
}

}  // namespace furrow

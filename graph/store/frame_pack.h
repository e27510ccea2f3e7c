#pragma once
// Many cache entries in one file: a foreach node's frames. A file per frame
// cost a create, a write and a rename each, and a failed open and stat to
// find it missing (a trivial frame 44.5 us in furrow-bench-engine, 4.7 in a
// pack); a pack appends them to one file, each
// record an entry exactly as cache_entry.h encodes it (its header names its
// key, its checksum covers it), so a pack needs no index of its own:
//
//   "FURROWP\0"  u32 format (1)   then records, each encode_entry()'s bytes
//
// A pack is written by one process (a writer per process and node, under a
// unique name) and only ever appended to, so a reader sees a prefix of it: a
// crash leaves at most a torn last record, which the scan stops at. A record
// whose checksum fails is skipped and reported (once: it is set aside); the
// ones after it still count. Bytes that are no record's start end a scan: a
// torn tail, or a hole a crashed parallel writer left; what lies after them
// is recomputed.
//
//   FramePackWriter w(cache_root / "objects" / "packs" / node_key.hex());
//   PackedEntry at = w.append(encode_entry(header, payload));
//   w.sync();                                   // all appended so far on disk
//   scan_pack(file, 0, [&](const PackedRecord& r) { ... });
//   std::string bytes = read_packed(at);        // the record, for decode_entry
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

#include "graph/store/cache_entry.h"

namespace furrow {

// Where a record lies.
struct PackedEntry {
  std::filesystem::path file;
  uint64_t offset = 0, length = 0;
};

class FramePackWriter {
 public:
  // Creates a new pack in `folder` (made when missing), named for this
  // process and call. Throws std::runtime_error naming the file on failure.
  explicit FramePackWriter(const std::filesystem::path& folder);
  ~FramePackWriter();
  FramePackWriter(const FramePackWriter&) = delete;
  FramePackWriter& operator=(const FramePackWriter&) = delete;
  // Appends one record (thread-safe; records from parallel callers do not
  // interleave). Throws naming the file when the write fails (disk full).
  PackedEntry append(std::string_view record);
  // Everything appended so far, and the pack's name in its folder, on disk.
  void sync();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::mutex mu_;
  uint64_t end_ = 0;
  bool named_durably_ = false;
};

// One record met by scan_pack: where it lies and what it holds (fault None:
// the whole record checked, checksum included).
struct PackedRecord {
  PackedEntry at;
  EntryFault fault = EntryFault::None;
  EntryHeader header;  // checked when fault is None; else what still parses (or empty)
  std::string_view payload;  // into the pack: valid during the call only
};

// Calls `each` for every record from byte `from` (0: the start; a later
// offset a previous scan returned) until it returns false, and returns the
// offset where the records seen end (the file's end, or a torn record's
// start): where a later scan of a growing pack goes on. A file that is not a
// pack gives fault BadMagic once and returns `from`.
uint64_t scan_pack(const std::filesystem::path& file, uint64_t from, const std::function<bool(const PackedRecord&)>& each);

// Marks a damaged record so that scans step over it from now on (its frame
// is recomputed elsewhere): rewrites its magic in place. False where the pack
// cannot be written (a read-only cache: it is reported again next time).
bool set_aside(const PackedEntry& at);

// A record's bytes, read back at `at` (empty when the file is shorter).
std::string read_packed(const PackedEntry& at);

}  // namespace furrow

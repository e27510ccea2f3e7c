#pragma once
// The file format of one disk-cache entry, written and read in this one
// place (DiskCache stores, loads, lists and checks entries through it):
//
//   "FURROWC\0"  u32 format (1)  u32 header length
//   header: u64 key.hi, u64 key.lo, str value type, u32 type version,
//           str node type, str node id, i64 seconds since the epoch written
//   u64 payload length  payload  u64 checksum (xxHash of header..payload)
//
//   std::string file = encode_entry(header, payload);
//   EntryPeek p = peek_entry(path);        // header and size only: cheap
//   DecodedEntry d = decode_entry(file);   // everything, checksum included
//   if (d.fault != EntryFault::None) warn(describe(d.fault));
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "graph/api/hash.h"

namespace furrow {

struct EntryHeader {
  Key key;
  std::string type;            // the value's type name, or the frame list's
  uint32_t type_version = 0;
  std::string node_type, node_id;
  int64_t written = 0;         // seconds since the epoch
};

// What is wrong with an entry file, if anything.
// Unreadable: there, and this process may not open it (another user's
// entry without read access) or the read failed: not damage, and said so.
enum class EntryFault { None, Missing, Unreadable, BadMagic, UnknownFormat, BadHeader, TruncatedHeader, Truncated, ChecksumMismatch };
// A few words for warnings and `furrow cache list` ("checksum mismatch").
const char* describe(EntryFault fault);

// The whole file for `header` and `payload`.
std::string encode_entry(const EntryHeader& header, std::string_view payload);

// The header and the file's size, checked against the lengths it states;
// the payload is neither read nor checksummed.
struct EntryPeek {
  EntryFault fault = EntryFault::None;
  EntryHeader header;
  uint64_t file_size = 0;
};
EntryPeek peek_entry(const std::filesystem::path& file);

// How long the entry starting at `bytes` is, from its prefix and header
// length alone (a pack's records lie back to back): None with `length` set,
// BadMagic / UnknownFormat / BadHeader for bytes that are no entry's start,
// TruncatedHeader when `bytes` ends before the length could be read. An
// entry set aside (mark_set_aside) has its length too, and `set_aside` true.
EntryFault entry_extent(std::string_view bytes, uint64_t& length, bool& set_aside);

// The 8 bytes that replace a damaged entry's magic in a pack, lengths kept,
// so that readers step over it without reporting it again.
std::string_view set_aside_magic();

// The header of an entry whose checksum failed, where it still parses: for
// saying which entry was damaged. False when it does not.
bool read_header_unchecked(std::string_view bytes, EntryHeader& header);

// A whole file, checksum included. `payload` views into `file`.
struct DecodedEntry {
  EntryFault fault = EntryFault::None;
  EntryHeader header;
  std::string_view payload;
};
DecodedEntry decode_entry(std::string_view file);

}  // namespace furrow

#include "graph/store/cache_entry.h"

#include <cstring>
#include <fstream>

#include "graph/api/binary_io.h"

namespace fs = std::filesystem;

namespace furrow {

namespace {
constexpr char kMagic[8] = {'F', 'U', 'R', 'R', 'O', 'W', 'C', '\0'};
constexpr char kSetAsideMagic[8] = {'F', 'U', 'R', 'R', 'O', 'W', 'X', '\0'};
constexpr uint32_t kFormat = 1;
constexpr size_t kPrefix = 16;           // magic, format, header length
constexpr uint32_t kMaxHeader = 1u << 20;

EntryHeader read_header_fields(BinaryReader& r) {
  EntryHeader h;
  h.key.hi = r.u64();
  h.key.lo = r.u64();
  h.type = r.str();
  h.type_version = r.u32();
  h.node_type = r.str();
  h.node_id = r.str();
  h.written = r.i64();
  return h;
}

// The prefix's checks, shared by peek and decode: the magic, the format and
// a header length that fits the file.
EntryFault check_prefix(const char* prefix, uint64_t file_size, uint32_t& header_length) {
  if (std::memcmp(prefix, kMagic, 8) != 0) return EntryFault::BadMagic;
  uint32_t format;
  std::memcpy(&format, prefix + 8, 4);
  std::memcpy(&header_length, prefix + 12, 4);
  if (format != kFormat) return EntryFault::UnknownFormat;
  if (header_length > kMaxHeader || kPrefix + uint64_t(header_length) + 16 > file_size) return EntryFault::BadHeader;
  return EntryFault::None;
}
}  // namespace

const char* describe(EntryFault f) {
  switch (f) {
    case EntryFault::None: return "intact";
    case EntryFault::Missing: return "missing";
    case EntryFault::Unreadable:
      return "unreadable";
    case EntryFault::BadMagic: return "bad magic";
    case EntryFault::UnknownFormat: return "unknown format";
    case EntryFault::BadHeader: return "bad header";
    case EntryFault::TruncatedHeader: return "truncated header";
    case EntryFault::Truncated: return "truncated";
    case EntryFault::ChecksumMismatch: return "checksum mismatch";
  }
  return "unknown fault";
}

std::string encode_entry(const EntryHeader& h, std::string_view payload) {
  BinaryWriter header;
  header.u64(h.key.hi);
  header.u64(h.key.lo);
  header.str(h.type);
  header.u32(h.type_version);
  header.str(h.node_type);
  header.str(h.node_id);
  header.i64(h.written);
  BinaryWriter file;
  file.bytes(kMagic, 8);
  file.u32(kFormat);
  file.u32(uint32_t(header.data().size()));
  file.bytes(header.data().data(), header.data().size());
  file.u64(payload.size());
  std::string body = file.take();
  body += payload;
  const uint64_t sum = checksum64(body.data() + kPrefix, body.size() - kPrefix);
  body.append(reinterpret_cast<const char*>(&sum), 8);
  return body;
}

EntryPeek peek_entry(const fs::path& p) {
  EntryPeek out;
  std::error_code ec;
  out.file_size = fs::file_size(p, ec);
  if (ec) return out.fault = EntryFault::Missing, out;
  std::ifstream in(p, std::ios::binary);
  if (!in.is_open()) return out.fault = EntryFault::Unreadable, out;
  char prefix[kPrefix];
  if (!in.read(prefix, kPrefix)) return out.fault = EntryFault::BadMagic, out;
  uint32_t hlen = 0;
  if ((out.fault = check_prefix(prefix, out.file_size, hlen)) != EntryFault::None) return out;
  std::string h(hlen + 8, '\0');  // the header and the payload length after it
  if (!in.read(h.data(), std::streamsize(h.size()))) return out.fault = EntryFault::TruncatedHeader, out;
  try {
    BinaryReader header(std::string_view(h).substr(0, hlen));
    out.header = read_header_fields(header);
  } catch (const CorruptData&) {
    return out.fault = EntryFault::BadHeader, out;
  }
  uint64_t plen;
  std::memcpy(&plen, h.data() + hlen, 8);
  if (kPrefix + uint64_t(hlen) + 8 + plen + 8 != out.file_size) out.fault = EntryFault::Truncated;
  return out;
}

std::string_view set_aside_magic() { return std::string_view(kSetAsideMagic, 8); }

EntryFault entry_extent(std::string_view bytes, uint64_t& length, bool& set_aside) {
  if (bytes.size() < kPrefix) return EntryFault::TruncatedHeader;
  set_aside = std::memcmp(bytes.data(), kSetAsideMagic, 8) == 0;
  char prefix[kPrefix];
  std::memcpy(prefix, bytes.data(), kPrefix);
  if (set_aside) std::memcpy(prefix, kMagic, 8);  // framed like any entry
  uint32_t hlen = 0;
  // The header length's bound checked against any size: the record's end is
  // what is being found.
  const EntryFault f = check_prefix(prefix, UINT64_MAX / 2, hlen);
  if (f != EntryFault::None) return f;
  if (bytes.size() < kPrefix + uint64_t(hlen) + 8) return EntryFault::TruncatedHeader;
  uint64_t plen;
  std::memcpy(&plen, bytes.data() + kPrefix + hlen, 8);
  if (plen > UINT64_MAX / 4) return EntryFault::BadHeader;
  length = kPrefix + uint64_t(hlen) + 8 + plen + 8;
  return EntryFault::None;
}

bool read_header_unchecked(std::string_view bytes, EntryHeader& header) {
  uint32_t hlen = 0;
  if (bytes.size() < kPrefix || check_prefix(bytes.data(), bytes.size(), hlen) != EntryFault::None) return false;
  try {
    BinaryReader r(bytes.substr(kPrefix, hlen));
    header = read_header_fields(r);
    return true;
  } catch (const CorruptData&) {
    return false;
  }
}

DecodedEntry decode_entry(std::string_view all) {
  DecodedEntry out;
  if (all.size() < 40) return out.fault = EntryFault::BadMagic, out;
  uint32_t hlen = 0;
  if ((out.fault = check_prefix(all.data(), all.size(), hlen)) != EntryFault::None) return out;
  uint64_t sum;
  std::memcpy(&sum, all.data() + all.size() - 8, 8);
  if (checksum64(all.data() + kPrefix, all.size() - kPrefix - 8) != sum) return out.fault = EntryFault::ChecksumMismatch, out;
  try {
    BinaryReader header(all.substr(kPrefix, hlen));
    out.header = read_header_fields(header);
    BinaryReader rest(all.substr(kPrefix + hlen, all.size() - kPrefix - hlen - 8));
    const uint64_t plen = rest.u64();
    if (plen != rest.remaining()) return out.fault = EntryFault::Truncated, out;
    out.payload = all.substr(kPrefix + hlen + 8, plen);
  } catch (const CorruptData&) {
    out.fault = EntryFault::BadHeader;
  }
  return out;
}

}  // namespace furrow

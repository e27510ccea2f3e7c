#include "nodes/stages/mesh_io/glb_container.h"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace furrow {

namespace {
constexpr uint32_t kMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr uint32_t kBinChunk = 0x004E4942;   // "BIN\0"

uint32_t u32_at(std::string_view b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);  // GLB is little-endian, as every machine Furrow builds on
  return v;
}
void put_u32(std::string& out, uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); }
}  // namespace

bool is_glb(std::string_view bytes) { return bytes.size() >= 12 && u32_at(bytes, 0) == kMagic; }

GlbParts split_glb(std::string_view bytes, const std::string& file) {
  if (!is_glb(bytes)) throw std::runtime_error(fmt::format("{}: not a GLB file (no 'glTF' magic at its start)", file));
  if (const uint32_t version = u32_at(bytes, 4); version != 2)
    throw std::runtime_error(fmt::format("{}: GLB version {}; Furrow reads glTF 2.0", file, version));
  const uint32_t length = u32_at(bytes, 8);
  if (length > bytes.size())
    throw std::runtime_error(fmt::format("{}: the GLB header says {} bytes, the file has {} (truncated?)", file, length, bytes.size()));
  GlbParts parts;
  size_t at = 12;
  bool first = true;
  while (at + 8 <= length) {
    const uint32_t chunk_length = u32_at(bytes, at), type = u32_at(bytes, at + 4);
    if (at + 8 + size_t(chunk_length) > length)
      throw std::runtime_error(fmt::format("{}: a GLB chunk at byte {} runs past the file's end", file, at));
    const std::string_view data = bytes.substr(at + 8, chunk_length);
    if (first && type != kJsonChunk) throw std::runtime_error(fmt::format("{}: the GLB's first chunk is not JSON", file));
    if (type == kJsonChunk && first) parts.json.assign(data);
    else if (type == kBinChunk && parts.bin.empty()) parts.bin.assign(data);
    // Other chunk types are reserved: skipped, as the specification says.
    first = false;
    at += 8 + size_t(chunk_length);
  }
  if (first) throw std::runtime_error(fmt::format("{}: the GLB has no chunks", file));
  return parts;
}

std::string join_glb(const GlbParts& parts) {
  std::string json = parts.json, bin = parts.bin;
  while (json.size() % 4) json.push_back(' ');
  while (bin.size() % 4) bin.push_back('\0');
  std::string out;
  const size_t total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
  put_u32(out, kMagic);
  put_u32(out, 2);
  put_u32(out, uint32_t(total));
  put_u32(out, uint32_t(json.size()));
  put_u32(out, kJsonChunk);
  out += json;
  if (!bin.empty()) {
    put_u32(out, uint32_t(bin.size()));
    put_u32(out, kBinChunk);
    out += bin;
  }
  return out;
}

}  // namespace furrow

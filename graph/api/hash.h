#pragma once
// Content hashing for cache keys: a 128-bit XXH3 digest fed field by field.
// Every field is length- or tag-prefixed so that ("ab","c") and ("a","bc")
// never collide.
#include <cstdint>
#include <string>
#include <string_view>
#include <filesystem>
#include <memory>

namespace furrow {

// A 128-bit content key. Printed as 32 lowercase hex digits.
struct Key {
  uint64_t hi = 0, lo = 0;
  bool operator==(const Key& o) const { return hi == o.hi && lo == o.lo; }
  bool operator!=(const Key& o) const { return !(*this == o); }
  bool operator<(const Key& o) const { return hi != o.hi ? hi < o.hi : lo < o.lo; }
  bool empty() const { return hi == 0 && lo == 0; }
  std::string hex() const;
  std::string short_hex() const { return hex().substr(0, 12); }
  static Key from_hex(std::string_view s);  // throws std::invalid_argument
};

struct KeyHash {
  size_t operator()(const Key& k) const { return static_cast<size_t>(k.lo ^ (k.hi * 0x9e3779b97f4a7c15ULL)); }
};

class Hasher {
 public:
  Hasher();
  ~Hasher();
  Hasher(const Hasher&) = delete;
  Hasher& operator=(const Hasher&) = delete;

  Hasher& add_bytes(const void* data, size_t n);       // raw, no prefix
  Hasher& add(std::string_view s);                      // length-prefixed
  Hasher& add(const char* s) { return add(std::string_view(s)); }
  Hasher& add(const std::string& s) { return add(std::string_view(s)); }
  Hasher& add(uint64_t v);
  Hasher& add(int64_t v) { return add(static_cast<uint64_t>(v)); }
  Hasher& add(int v) { return add(static_cast<uint64_t>(static_cast<int64_t>(v))); }
  Hasher& add(unsigned v) { return add(static_cast<uint64_t>(v)); }
  Hasher& add(double v);                                // -0.0 and NaNs are canonicalised
  Hasher& add(bool v) { return add(static_cast<uint64_t>(v ? 1 : 0)); }
  Hasher& add(const Key& k);
  // Hash of a whole file's bytes (streamed), prefixed by its size.
  Hasher& add_file_content(const std::filesystem::path& p);

  Key digest() const;

 private:
  struct State;
  std::unique_ptr<State> st_;
};

// 64-bit checksum of a buffer (cache entry integrity).
uint64_t checksum64(const void* data, size_t n);

// For Node::hash: a file's content when it exists, else a marker that it is
// missing (so compute's own error names it, and creating it recomputes).
Hasher& hash_file_or_absence(Hasher& h, const std::filesystem::path& p);

}  // namespace furrow

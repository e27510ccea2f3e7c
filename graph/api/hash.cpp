#include "graph/api/hash.h"

#include <xxhash.h>
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace furrow {

std::string Key::hex() const {
  static const char* digits = "0123456789abcdef";
  std::string s(32, '0');
  for (int i = 0; i < 16; ++i) {
    s[15 - i] = digits[(hi >> (4 * i)) & 0xf];
    s[31 - i] = digits[(lo >> (4 * i)) & 0xf];
  }
  return s;
}

Key Key::from_hex(std::string_view s) {
  if (s.size() != 32) throw std::invalid_argument("key must be 32 hex digits");
  auto parse = [](std::string_view part) {
    uint64_t v = 0;
    for (char c : part) {
      int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : -1;
      if (d < 0) throw std::invalid_argument("key must be lowercase hex");
      v = (v << 4) | static_cast<uint64_t>(d);
    }
    return v;
  };
  return Key{parse(s.substr(0, 16)), parse(s.substr(16))};
}

struct Hasher::State {
  XXH3_state_t* s = XXH3_createState();
  State() { XXH3_128bits_reset(s); }
  ~State() { XXH3_freeState(s); }
};

Hasher::Hasher() : st_(std::make_unique<State>()) {}
Hasher::~Hasher() = default;

Hasher& Hasher::add_bytes(const void* data, size_t n) {
  XXH3_128bits_update(st_->s, data, n);
  return *this;
}

Hasher& Hasher::add(uint64_t v) {
  unsigned char b[8];
  for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
  return add_bytes(b, 8);
}

Hasher& Hasher::add(std::string_view s) {
  add(static_cast<uint64_t>(s.size()));
  return add_bytes(s.data(), s.size());
}

Hasher& Hasher::add(double v) {
  if (v == 0.0) v = 0.0;                       // fold -0.0
  if (std::isnan(v)) v = std::numeric_limits<double>::quiet_NaN();
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  return add(bits);
}

Hasher& Hasher::add(const Key& k) { return add(k.hi).add(k.lo); }

Hasher& Hasher::add_file_content(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}: {}", p.string(), std::strerror(errno)));
  std::vector<char> buf(1 << 20);
  uint64_t total = 0;
  Hasher inner;
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    auto got = static_cast<size_t>(in.gcount());
    inner.add_bytes(buf.data(), got);
    total += got;
  }
  if (in.bad()) throw std::runtime_error("cannot read " + p.string() + " to its end");
  return add(total).add(inner.digest());
}

Key Hasher::digest() const {
  XXH128_hash_t h = XXH3_128bits_digest(st_->s);
  return Key{h.high64, h.low64};
}

uint64_t checksum64(const void* data, size_t n) { return XXH3_64bits(data, n); }

Hasher& hash_file_or_absence(Hasher& h, const std::filesystem::path& p) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(p, ec)) return h.add("file").add_file_content(p);
  return h.add("missing").add(p.string());
}

}  // namespace furrow

#pragma once
// Little-endian binary writer/reader for the cache's versioned value format.
// The reader checks every length against what is left, so a truncated or
// corrupt payload throws CorruptData instead of reading past the end.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace furrow {

struct CorruptData : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class BinaryWriter {
 public:
  void bytes(const void* p, size_t n) {
    if (n) buf_.append(static_cast<const char*>(p), n);  // p may be null when n is 0
  }
  void u8(uint8_t v) { bytes(&v, 1); }
  void u32(uint32_t v) { bytes(&v, 4); }
  void u64(uint64_t v) { bytes(&v, 8); }
  void i64(int64_t v) { bytes(&v, 8); }
  void f64(double v) { bytes(&v, 8); }
  void str(std::string_view s) { u64(s.size()); bytes(s.data(), s.size()); }
  template <class T>
  void pod_vector(const std::vector<T>& v) {
    u64(v.size());
    bytes(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  void pod_array(const T* p, size_t count) {
    u64(count);
    bytes(p, count * sizeof(T));
  }
  const std::string& data() const { return buf_; }
  std::string take() { return std::move(buf_); }

 private:
  std::string buf_;
};

class BinaryReader {
 public:
  explicit BinaryReader(std::string_view d) : d_(d) {}
  void bytes(void* p, size_t n) {
    need(n);
    if (n) std::memcpy(p, d_.data() + pos_, n);  // an empty vector's data() may be null: memcpy's UB (UBSan found it)
    pos_ += n;
  }
  uint8_t u8() { uint8_t v; bytes(&v, 1); return v; }
  uint32_t u32() { uint32_t v; bytes(&v, 4); return v; }
  uint64_t u64() { uint64_t v; bytes(&v, 8); return v; }
  int64_t i64() { int64_t v; bytes(&v, 8); return v; }
  double f64() { double v; bytes(&v, 8); return v; }
  std::string str() {
    uint64_t n = u64();
    need(n);
    std::string s(d_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  template <class T>
  std::vector<T> pod_vector() {
    uint64_t n = u64();
    if (n > remaining() / (sizeof(T) ? sizeof(T) : 1)) throw CorruptData("vector length past end of data");
    std::vector<T> v(n);
    bytes(v.data(), n * sizeof(T));
    return v;
  }
  // Reads a count and checks it against an expected element count.
  template <class T>
  void pod_array(T* p, size_t expected) {
    uint64_t n = u64();
    if (n != expected) throw CorruptData("array length mismatch");
    bytes(p, n * sizeof(T));
  }
  size_t remaining() const { return d_.size() - pos_; }
  bool at_end() const { return pos_ == d_.size(); }

 private:
  void need(uint64_t n) const {
    if (n > remaining()) throw CorruptData("unexpected end of data");
  }
  std::string_view d_;
  size_t pos_ = 0;
};

}  // namespace furrow

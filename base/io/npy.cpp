#include "base/io/npy.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "base/io/atomic_file.h"

namespace furrow {

namespace {
std::string header(const char* descr, const std::vector<size_t>& shape) {
  std::string dims;
  for (size_t d : shape) dims += std::to_string(d) + ",";
  if (shape.size() > 1) dims.pop_back();
  std::string h = fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': ({}), }}", descr, dims);
  size_t total = 10 + h.size() + 1;
  h.append((64 - total % 64) % 64, ' ');
  h += '\n';
  std::string out = "\x93NUMPY";
  out += char(1);
  out += char(0);
  uint16_t len = static_cast<uint16_t>(h.size());
  out += char(len & 0xff);
  out += char(len >> 8);
  return out + h;
}

template <class T>
void write_impl(const std::filesystem::path& path, const std::vector<size_t>& shape, const T* data, const char* descr) {
  size_t n = 1;
  for (size_t d : shape) n *= d;
  std::string bytes = header(descr, shape);
  bytes.append(reinterpret_cast<const char*>(data), n * sizeof(T));
  write_file_atomic(path, bytes);
}
}  // namespace

void write_npy(const std::filesystem::path& path, const std::vector<size_t>& shape, const float* data) {
  write_impl(path, shape, data, "<f4");
}
void write_npy(const std::filesystem::path& path, const std::vector<size_t>& shape, const double* data) {
  write_impl(path, shape, data, "<f8");
}

NpyArray read_npy(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto bad = [&](const std::string& why) { return std::runtime_error(fmt::format("{}: not a supported .npy file: {}", path.string(), why)); };
  if (all.size() < 10 || all.compare(0, 6, "\x93NUMPY") != 0) throw bad("missing magic");
  size_t hlen = static_cast<unsigned char>(all[8]) | (static_cast<unsigned char>(all[9]) << 8);
  if (all.size() < 10 + hlen) throw bad("truncated header");
  std::string h = all.substr(10, hlen);
  bool f4 = h.find("'<f4'") != std::string::npos, f8 = h.find("'<f8'") != std::string::npos;
  if (!f4 && !f8) throw bad("only little-endian float32/float64 arrays are read");
  if (h.find("'fortran_order': True") != std::string::npos) throw bad("Fortran order is not supported");
  auto a = h.find("'shape': ("), b = h.find(')', a);
  if (a == std::string::npos || b == std::string::npos) throw bad("no shape");
  NpyArray arr;
  std::stringstream ss(h.substr(a + 10, b - a - 10));
  std::string tok;
  size_t n = 1;
  while (std::getline(ss, tok, ',')) {
    if (tok.find_first_not_of(' ') == std::string::npos) continue;
    arr.shape.push_back(std::stoul(tok));
    n *= arr.shape.back();
  }
  size_t elem = f4 ? 4 : 8, off = 10 + hlen;
  if (all.size() - off != n * elem) throw bad(fmt::format("expected {} bytes of data, found {}", n * elem, all.size() - off));
  arr.data.resize(n);
  for (size_t i = 0; i < n; ++i) {
    if (f4) { float f; std::memcpy(&f, all.data() + off + 4 * i, 4); arr.data[i] = f; }
    else std::memcpy(&arr.data[i], all.data() + off + 8 * i, 8);
  }
  return arr;
}

}  // namespace furrow

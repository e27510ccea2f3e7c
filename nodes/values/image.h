#pragma once
// 8-bit images (renders, thumbnails, figures): H×W×C bytes, C = 1 (grey) or
// 3 (stored B, G, R as OpenCV does). Exports as PNG.
#include <cstdint>
#include <vector>

#include "graph/api/value.h"

namespace furrow {

struct Image final : Value {
  int height = 0, width = 0, channels = 3;
  std::vector<uint8_t> pixels;  // row-major, channels interleaved

  Image() = default;
  Image(int h, int w, int c) : height(h), width(w), channels(c), pixels(size_t(h) * size_t(w) * size_t(c), 0) {}

  static constexpr const char* kType = "image";  // the name registered, declared and shown

  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override { return sizeof(*this) + pixels.size(); }
  // .png (default) or .jpg
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

}  // namespace furrow

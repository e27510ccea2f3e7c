#pragma once
// H×W×C float maps (wrinkle tensors, images) with an optional validity mask.
// Storage is row-major, channels interleaved: data[(y*W + x)*C + c].
#include <cstdint>
#include <vector>

#include "graph/api/value.h"

namespace furrow {

struct FloatMap final : Value {
  int height = 0, width = 0, channels = 1;
  std::vector<float> data;
  std::vector<uint8_t> mask;  // empty: every texel valid; else H*W, nonzero = valid

  FloatMap() = default;
  FloatMap(int h, int w, int c = 1, float fill = 0.f)
      : height(h), width(w), channels(c), data(size_t(h) * size_t(w) * size_t(c), fill) {}

  float& at(int y, int x, int c = 0) { return data[(size_t(y) * size_t(width) + size_t(x)) * size_t(channels) + size_t(c)]; }
  float at(int y, int x, int c = 0) const { return data[(size_t(y) * size_t(width) + size_t(x)) * size_t(channels) + size_t(c)]; }
  bool valid(int y, int x) const { return mask.empty() || mask[size_t(y) * size_t(width) + size_t(x)] != 0; }

  static constexpr const char* kType = "float_map";  // the name registered, declared and shown

  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override { return sizeof(*this) + data.size() * sizeof(float) + mask.size(); }
  // No extension: writes NAME.npy (float32, H×W×C), NAME.exr (32-bit float,
  // the mask as alpha; exr_file.h) and a viewable NAME.png. ".npy", ".exr" or
  // ".png" writes just that one; ".png16" writes NAME.png as 16-bit grey with
  // its scale in NAME.png.json (value = (pixel - 32768) * scale), or for 3
  // channels in 0..1 (a normal map) a 16-bit RGB PNG (value · 65535).
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

// Colour-codes channel 0 for viewing: a diverging blue-white-red ramp
// symmetric about 0 when the map has both signs, otherwise a grey ramp from
// min to max; masked-out texels are dark grey. Writes an 8-bit RGB PNG.
void write_map_png(const FloatMap& m, const std::filesystem::path& file);

}  // namespace furrow

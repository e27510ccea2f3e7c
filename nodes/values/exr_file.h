#pragma once
// OpenEXR files for float maps: 32-bit float channels, the validity mask as
// alpha, written in memory and renamed into place (atomic like every export).
// Plain arrays in and out, so nothing here depends on the graph engine.
//
//   ExrImage img{h, w, 1, values, mask};     // values row-major, channels interleaved
//   write_exr("map.exr", img);
//   ExrImage back = read_exr("map.exr");      // same size, values and mask
#include <cstdint>
#include <filesystem>
#include <vector>

namespace furrow {

struct ExrImage {
  int height = 0, width = 0, channels = 1;
  std::vector<float> data;     // H*W*C, data[(y*W + x)*C + c]
  std::vector<uint8_t> mask;   // empty: every texel valid; else H*W, nonzero = valid
};

// Channel names: one channel is "Y" (how VFX tools read a single float
// channel), three are R,G,B, others C0, C1, ...; a mask adds "A" (1 valid,
// 0 not). ZIP compression, lossless. Throws std::runtime_error naming the file.
void write_exr(const std::filesystem::path& file, const ExrImage& image);

// Reads what write_exr writes, and any scanline or tiled EXR whose channels
// are Y, R/G/B or C0.. (others are ignored); "A" becomes the mask (> 0.5 valid).
ExrImage read_exr(const std::filesystem::path& file);

}  // namespace furrow

#pragma once
// A stack of square one-channel maps with their validity masks: what the VAE
// trains on and produces, as plain arrays (no libtorch in this header).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace furrow {

struct MapSet {
  int size = 0;                 // each map is size × size
  std::vector<float> values;    // count × size × size, row-major, in displacement units
  std::vector<uint8_t> masks;   // same layout, nonzero = valid texel; empty = all valid
  size_t count() const { return size ? values.size() / (size_t(size) * size_t(size)) : 0; }
  size_t texels() const { return size_t(size) * size_t(size); }
};

}  // namespace furrow

#pragma once
// Masked operations on float maps held as plain arrays: Gaussian blur,
// resampling, difference and statistics. `mask` may be empty (all valid);
// otherwise it has rows*cols entries, nonzero = valid. Used for wrinkle maps
// (error heat maps, Table-1 statistics) and images.
#include <cstdint>
#include <vector>

namespace furrow::mapops {

struct Map {
  int rows = 0, cols = 0;
  std::vector<float> data;     // rows*cols, row-major
  std::vector<uint8_t> mask;   // empty or rows*cols
};

// Normalised (masked) Gaussian blur: invalid texels neither contribute nor
// receive; sigma in texels. sigma 0 returns the input.
Map gaussian_blur(const Map& in, double sigma);

// Resamples to rows×cols (area averaging when shrinking, bilinear when growing);
// the mask is resampled with nearest neighbour.
Map resize(const Map& in, int rows, int cols);

// a - b (or |a - b|); valid where both are valid. Sizes must match.
Map difference(const Map& a, const Map& b, bool absolute);

struct Stats {
  double count = 0, mean = 0, sd = 0, min = 0, max = 0, median = 0, rms = 0;
};
// Statistics over valid texels (of |x| when `absolute`).
Stats statistics(const Map& in, bool absolute);

}  // namespace furrow::mapops

#pragma once
// Fractal (fBm) 3-D gradient noise sampled on a 2-D grid: smooth, band-limited
// random fields for procedural detail (static skin texture, test maps).
// Deterministic for a given seed on every platform (own permutation shuffle).
#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace furrow {

struct NoiseParams {
  double feature_size = 32;  // wavelength of the first octave, in texels
  int octaves = 4;           // each next octave halves the wavelength
  double persistence = 0.5;  // amplitude ratio between octaves
  uint64_t seed = 1;
};

class GradientNoise3 {
 public:
  explicit GradientNoise3(uint64_t seed);
  // Improved Perlin noise; about -1..1, zero at integer lattice points.
  double operator()(double x, double y, double z) const;

 private:
  std::array<int, 512> perm_;
};

// rows×cols samples; sample (r, c) is at (c, r, z·feature_size) in texel units.
// The result is normalised to unit peak amplitude over the octaves.
Eigen::MatrixXf fractal_noise(int rows, int cols, const NoiseParams& p, double z = 0);

}  // namespace furrow

#include "nodes/stages/noise/fractal_noise.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace furrow {

GradientNoise3::GradientNoise3(uint64_t seed) {
  std::array<int, 256> p;
  for (int i = 0; i < 256; ++i) p[i] = i;
  std::mt19937_64 rng(seed);
  for (int i = 255; i > 0; --i) {  // Fisher-Yates with the raw engine: same on every standard library
    int j = int(rng() % uint64_t(i + 1));
    std::swap(p[i], p[j]);
  }
  for (int i = 0; i < 512; ++i) perm_[i] = p[i & 255];
}

namespace {
inline double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
inline double lerp(double t, double a, double b) { return a + t * (b - a); }
inline double grad(int hash, double x, double y, double z) {
  int h = hash & 15;
  double u = h < 8 ? x : y, v = h < 4 ? y : (h == 12 || h == 14) ? x : z;
  return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}
}  // namespace

double GradientNoise3::operator()(double x, double y, double z) const {
  double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  int X = int(int64_t(fx) & 255), Y = int(int64_t(fy) & 255), Z = int(int64_t(fz) & 255);
  x -= fx; y -= fy; z -= fz;
  double u = fade(x), v = fade(y), w = fade(z);
  const auto& P = perm_;
  int A = P[X] + Y, AA = P[A] + Z, AB = P[A + 1] + Z, B = P[X + 1] + Y, BA = P[B] + Z, BB = P[B + 1] + Z;
  return lerp(w,
              lerp(v, lerp(u, grad(P[AA], x, y, z), grad(P[BA], x - 1, y, z)),
                   lerp(u, grad(P[AB], x, y - 1, z), grad(P[BB], x - 1, y - 1, z))),
              lerp(v, lerp(u, grad(P[AA + 1], x, y, z - 1), grad(P[BA + 1], x - 1, y, z - 1)),
                   lerp(u, grad(P[AB + 1], x, y - 1, z - 1), grad(P[BB + 1], x - 1, y - 1, z - 1))));
}

Eigen::MatrixXf fractal_noise(int rows, int cols, const NoiseParams& p, double z) {
  if (rows <= 0 || cols <= 0) throw std::invalid_argument("fractal_noise: size must be positive");
  if (p.octaves < 1 || p.feature_size <= 0) throw std::invalid_argument("fractal_noise: octaves >= 1 and feature_size > 0");
  GradientNoise3 n(p.seed);
  Eigen::MatrixXf out(rows, cols);
  double norm = 0;
  for (int o = 0; o < p.octaves; ++o) norm += std::pow(p.persistence, o);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      double sum = 0, amp = 1, freq = 1.0 / p.feature_size;
      for (int o = 0; o < p.octaves; ++o) {
        // Octaves are offset so their lattices do not line up.
        sum += amp * n(c * freq + 17.3 * o, r * freq + 31.7 * o, z + 5.1 * o);
        amp *= p.persistence;
        freq *= 2;
      }
      out(r, c) = float(sum / norm);
    }
  return out;
}

}  // namespace furrow

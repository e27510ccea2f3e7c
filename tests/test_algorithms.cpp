// The algorithms behind the tour's nodes, without the engine.
#include <gtest/gtest.h>

#include <cmath>

#include "nodes/stages/noise/fractal_noise.h"
#include "plugins/mapops/map_ops.h"

using namespace furrow;

TEST(FractalNoise, DeterministicBoundedAndSeedDependent) {
  NoiseParams p;
  p.seed = 5;
  auto a = fractal_noise(40, 50, p), b = fractal_noise(40, 50, p);
  EXPECT_EQ(a, b);
  EXPECT_LE(a.cwiseAbs().maxCoeff(), 1.0f);
  EXPECT_GT(a.cwiseAbs().maxCoeff(), 0.05f);
  p.seed = 6;
  EXPECT_NE(fractal_noise(40, 50, p), a);
  GradientNoise3 n(1);
  EXPECT_DOUBLE_EQ(n(3, 4, 5), 0.0);  // gradient noise vanishes on the lattice
}

TEST(MapOps, BlurPreservesConstantsAndRespectsMask) {
  mapops::Map m{10, 10, std::vector<float>(100, 2.f), {}};
  auto b = mapops::gaussian_blur(m, 2.0);
  for (float x : b.data) EXPECT_NEAR(x, 2.f, 1e-5);
  // A masked-out texel holding garbage must not leak into its neighbours.
  m.mask.assign(100, 1);
  m.mask[55] = 0;
  m.data[55] = 1000.f;
  b = mapops::gaussian_blur(m, 1.5);
  EXPECT_NEAR(b.data[54], 2.f, 1e-4);
  EXPECT_EQ(b.data[55], 1000.f);
}

TEST(MapOps, StatisticsMatchHandComputedValues) {
  mapops::Map m{1, 5, {1, -2, 3, -4, 100}, {1, 1, 1, 1, 0}};
  auto s = mapops::statistics(m, true);  // |x| over 1, 2, 3, 4
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_NEAR(s.sd, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_NEAR(s.rms, std::sqrt(30.0 / 4.0), 1e-12);
}

TEST(MapOps, DifferenceAndResize) {
  mapops::Map a{2, 2, {1, 2, 3, 4}, {}}, b{2, 2, {4, 3, 2, 1}, {1, 1, 0, 1}};
  auto d = mapops::difference(a, b, true);
  EXPECT_EQ(d.data, (std::vector<float>{3, 1, 1, 3}));
  EXPECT_EQ(d.mask, b.mask);
  mapops::Map big{4, 4, std::vector<float>(16, 0.f), {}};
  for (int i = 0; i < 16; ++i) big.data[size_t(i)] = float(i % 4 < 2 ? 1 : 3);
  auto small = mapops::resize(big, 2, 2);
  EXPECT_EQ(small.data, (std::vector<float>{1, 3, 1, 3}));  // area averaging
  EXPECT_THROW(mapops::difference(a, big, false), std::invalid_argument);
}

#include "nodes/stages/learning/channel_sums.h"

namespace furrow {

namespace {
constexpr int kLanes = 8;  // independent running sums: one waits on each add's latency

double combined(const double* lanes) {
  return ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
}

// Σa and Σa·b of one row of `s` floats (b == a: Σa and Σa²), added to the totals.
void row_sums(const float* a, const float* b, int64_t s, double& sum, double& sum_product) {
  double p[kLanes] = {}, q[kLanes] = {};
  int64_t i = 0;
  for (; i + kLanes <= s; i += kLanes)
    for (int k = 0; k < kLanes; ++k) {
      const double v = a[i + k];
      p[k] += v;
      q[k] += v * double(b[i + k]);
    }
  for (; i < s; ++i) p[i % kLanes] += double(a[i]), q[i % kLanes] += double(a[i]) * double(b[i]);
  sum += combined(p), sum_product += combined(q);
}

void sums(const float* a, const float* b, int64_t n, int64_t c, int64_t s, int64_t c0, int64_t c1, double* sum, double* sum_product) {
  for (int64_t k = c0; k < c1; ++k) sum[k] = 0, sum_product[k] = 0;
  if (s == 1) {  // [N, C]: a channel's values are strided, so run along the channels
    for (int64_t i = 0; i < n; ++i) {
      const float *ra = a + i * c, *rb = b + i * c;
      for (int64_t k = c0; k < c1; ++k) {
        const double v = ra[k];
        sum[k] += v, sum_product[k] += v * double(rb[k]);
      }
    }
    return;
  }
  for (int64_t i = 0; i < n; ++i)
    for (int64_t k = c0; k < c1; ++k) {
      const int64_t at = (i * c + k) * s;
      row_sums(a + at, b + at, s, sum[k], sum_product[k]);
    }
}
}  // namespace

void channel_sums(const float* x, int64_t n, int64_t c, int64_t s, int64_t c0, int64_t c1, double* sum, double* sum_sq) {
  sums(x, x, n, c, s, c0, c1, sum, sum_sq);
}

void channel_sums_of_product(const float* g, const float* x, int64_t n, int64_t c, int64_t s, int64_t c0, int64_t c1, double* sum_g,
                             double* sum_gx) {
  sums(g, x, n, c, s, c0, c1, sum_g, sum_gx);
}

void scaled_minus_line(const float* g, const float* x, int64_t n, int64_t c, int64_t s, int64_t c0, int64_t c1, const float* scale,
                       const float* slope, const float* offset, float* dx) {
  if (s == 1) {  // [N, C]: along the channels
    for (int64_t i = 0; i < n; ++i) {
      const float *rg = g + i * c, *rx = x + i * c;
      float* rd = dx + i * c;
      for (int64_t k = c0; k < c1; ++k) rd[k] = rg[k] * scale[k] - rx[k] * slope[k] - offset[k];
    }
    return;
  }
  for (int64_t i = 0; i < n; ++i)
    for (int64_t k = c0; k < c1; ++k) {
      const int64_t at = (i * c + k) * s;
      const float a = scale[k], b = slope[k], o = offset[k];
      const float *rg = g + at, *rx = x + at;
      float* rd = dx + at;
      for (int64_t j = 0; j < s; ++j) rd[j] = rg[j] * a - rx[j] * b - o;
    }
}

}  // namespace furrow

#pragma once
// The per-channel sums a batch norm over several ranks needs, and its
// backward pass's elementwise step, each in one pass over plain arrays
// (no libtorch): batch norm's cost is memory traffic, and the same work
// as separate tensor operations reads the activations five times more.
// A tensor [N, C, S...] is N × C rows of S contiguous floats; the sums are
// in double, in a fixed order (the same bits on every run and thread count).
//
//   std::vector<double> sum(C), sum_sq(C);
//   channel_sums(x, N, C, S, 0, C, sum.data(), sum_sq.data());  // Σx, Σx² per channel
#include <cstdint>

namespace furrow {

// Σx and Σx² of channels [c0, c1) of x, into sum[c0 .. c1) and sum_sq[c0 .. c1)
// (written, not added to).
void channel_sums(const float* x, int64_t n, int64_t c, int64_t s, int64_t c0, int64_t c1, double* sum, double* sum_sq);
// Σg and Σg·x of channels [c0, c1), likewise.
void channel_sums_of_product(const float* g, const float* x, int64_t n, int64_t c, int64_t s, int64_t c0, int64_t c1, double* sum_g,
                             double* sum_gx);
// dx = g·scale - x·slope - offset, per channel, for channels [c0, c1).
void scaled_minus_line(const float* g, const float* x, int64_t n, int64_t c, int64_t s, int64_t c0, int64_t c1, const float* scale,
                       const float* slope, const float* offset, float* dx);

}  // namespace furrow

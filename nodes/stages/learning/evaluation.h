#pragma once
// Table 1's per-element error (paper section 5.2): the absolute per-texel
// difference between predicted and true maps inside the UV mask, over a
// whole test split, as mean ± SD and median. Plain C++.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "nodes/stages/learning/map_set.h"

namespace furrow {

struct ErrorStats {
  double mean = 0, sd = 0, median = 0, max = 0;
  size_t texels = 0;
};

// The statistics gathered a map at a time, so a test split need not be in
// memory: count, mean, SD and max exact; the median from a histogram of
// log-spaced bins (10,000 a decade from 1e-12 to 1e4: within 0.012% of the
// exact median; smaller errors count as 0).
class ErrorAccumulator {
 public:
  ErrorAccumulator();
  // `texels` values of one map (or several, back to back); `mask` may be null
  // (all valid); `error_map`, when given, receives |predicted − truth| (0
  // outside the mask).
  void add(const float* truth, const float* predicted, const uint8_t* mask, size_t texels, float* error_map = nullptr);
  ErrorStats result() const;

 private:
  std::vector<uint64_t> bins_;  // bins_[0]: below the lowest bin (as 0)
  uint64_t count_ = 0;
  double sum_ = 0, sq_ = 0, max_ = 0;
};

// `predicted` holds as many maps as `truth`, same size; the truth's masks decide
// which texels count. `error_maps`, when given, receives |predicted − truth|
// per texel (0 outside the mask), in the truth's layout.
ErrorStats map_errors(const MapSet& truth, const std::vector<float>& predicted, std::vector<float>* error_maps = nullptr);

}  // namespace furrow

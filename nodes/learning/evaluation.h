#pragma once
// Table 1's per-element error (paper section 5.2): the absolute per-texel
// difference between predicted and true maps inside the UV mask, over a
// whole test split, as mean ± SD and median. Plain C++.
#include <cstddef>
#include <vector>

#include "nodes/learning/map_set.h"

namespace furrow {

struct ErrorStats {
  double mean = 0, sd = 0, median = 0, max = 0;
  size_t texels = 0;
};

// `predicted` holds as many maps as `truth`, same size; the truth's masks decide
// which texels count. `error_maps`, when given, receives |predicted − truth|
// per texel (0 outside the mask), in the truth's layout.
ErrorStats map_errors(const MapSet& truth, const std::vector<float>& predicted, std::vector<float>* error_maps = nullptr);

}  // namespace furrow

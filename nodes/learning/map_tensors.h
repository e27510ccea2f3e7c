#pragma once
// MapSet <-> N×1×S×S float tensors (internal: libtorch).
#include <torch/torch.h>

#include "nodes/learning/map_set.h"

namespace furrow {

// Values divided by `scale` (network units).
torch::Tensor maps_tensor(const MapSet& m, double scale);
// 1 where valid, 0 elsewhere (all ones when the set has no masks).
torch::Tensor masks_tensor(const MapSet& m);

}  // namespace furrow

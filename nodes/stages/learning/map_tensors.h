#pragma once
// MapSet <-> N×1×S×S float tensors (internal: libtorch).
#include <torch/torch.h>

#include "nodes/stages/learning/map_encoding.h"
#include "nodes/stages/learning/map_set.h"

namespace furrow {

// Values in network units (encoded).
torch::Tensor maps_tensor(const MapSet& m, const MapEncoding& e);
// The inverse, for a network output: displacement units, within the
// training maps' range (network values clamped to ±1).
torch::Tensor decode_maps(const torch::Tensor& network_values, const MapEncoding& e);
// 1 where valid, 0 elsewhere (all ones when the set has no masks).
torch::Tensor masks_tensor(const MapSet& m);

}  // namespace furrow

#pragma once
// The wrinkle generator's parameters as node params, shared by every node
// that generates ground-truth wrinkles (face.wrinkles, capture.synthesize).
#include "graph/api/param_binding.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"

namespace furrow {

inline const ParamBinding<WrinkleParams>& wrinkle_params() {
  static const auto binding = ParamBinding<WrinkleParams>()
      .add("wavelength", &WrinkleParams::wavelength, "crest spacing for an average subject (model units)", 1e-6, 1e6)
      .add("depth", &WrinkleParams::depth, "furrow depth at saturating compression (model units)", 0, 1e6)
      .add("strain_threshold", &WrinkleParams::strain_threshold, "compression below which skin stays smooth", 0, 1)
      .add("strain_saturation", &WrinkleParams::strain_saturation, "compression scale at which depth saturates", 1e-6, 10)
      .add("sharpness", &WrinkleParams::sharpness, "furrow profile exponent (larger: narrower furrows)", 0.5, 50)
      .add("subject_variation", &WrinkleParams::subject_variation, "spread of wavelength/depth/sharpness across subjects", 0, 0.9)
      .add("irregularity", &WrinkleParams::irregularity, "0: straight even furrows; 1: real skin's broken, wobbling lines", 0, 2)
      .add("fold_depth", &WrinkleParams::fold_depth, "a fold zone's single crease, relative to a furrow's depth", 0, 10)
      .add("fine_detail", &WrinkleParams::fine_detail, "amplitude of the static fine detail at age 35 (model units)", 0, 1e6)
      .add("fine_detail_size", &WrinkleParams::fine_detail_size, "feature size of the fine detail (model units)", 1e-6, 1e6)
      .add("smoothing", &WrinkleParams::smoothing_iterations, "smoothing passes over the strain field", 0, 100)
      .add("wrinkle_seed", &WrinkleParams::seed, "seed of the furrow irregularity and fine detail", 0, 1e15);
  return binding;
}

}  // namespace furrow

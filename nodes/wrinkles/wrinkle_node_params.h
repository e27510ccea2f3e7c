#pragma once
// The wrinkle generator's parameters as node params, shared by every node
// that generates ground-truth wrinkles (face.wrinkles, capture.synthesize).
#include "graph/node.h"
#include "nodes/wrinkles/strain_wrinkles.h"

namespace furrow {

inline NodeSpec& add_wrinkle_params(NodeSpec& s) {
  const WrinkleParams d;
  return s.param_float("wavelength", d.wavelength, "crest spacing for an average subject (model units)", 1e-6, 1e6)
      .param_float("depth", d.depth, "furrow depth at saturating compression (model units)", 0, 1e6)
      .param_float("strain_threshold", d.strain_threshold, "compression below which skin stays smooth", 0, 1)
      .param_float("strain_saturation", d.strain_saturation, "compression scale at which depth saturates", 1e-6, 10)
      .param_float("sharpness", d.sharpness, "furrow profile exponent (larger: narrower furrows)", 0.5, 50)
      .param_float("subject_variation", d.subject_variation, "spread of wavelength/depth/sharpness across subjects", 0, 0.9)
      .param_float("fine_detail", d.fine_detail, "amplitude of the static fine detail (model units)", 0, 1e6)
      .param_float("fine_detail_size", d.fine_detail_size, "feature size of the fine detail (model units)", 1e-6, 1e6)
      .param_int("smoothing", d.smoothing_iterations, "smoothing passes over the strain field", 0, 100)
      .param_int("wrinkle_seed", int64_t(d.seed), "seed of the furrow irregularity and fine detail", 0, 1e15);
}

inline WrinkleParams wrinkle_params_from(const Params& p) {
  WrinkleParams w;
  w.wavelength = p.get_float("wavelength");
  w.depth = p.get_float("depth");
  w.strain_threshold = p.get_float("strain_threshold");
  w.strain_saturation = p.get_float("strain_saturation");
  w.sharpness = p.get_float("sharpness");
  w.subject_variation = p.get_float("subject_variation");
  w.fine_detail = p.get_float("fine_detail");
  w.fine_detail_size = p.get_float("fine_detail_size");
  w.smoothing_iterations = int(p.get_int("smoothing"));
  w.seed = uint64_t(p.get_int("wrinkle_seed"));
  return w;
}

}  // namespace furrow

#include "nodes/stages/learning/map_tensors.h"

namespace furrow {

torch::Tensor maps_tensor(const MapSet& m, const MapEncoding& e) {
  const int64_t n = int64_t(m.count()), s = m.size;
  auto t = torch::from_blob(const_cast<float*>(m.values.data()), {n, 1, s, s}, torch::kFloat).clone();
  if (e.kind == "asinh") return torch::asinh(t / e.knee) / std::asinh(e.range / e.knee);
  return t / e.range;
}

torch::Tensor decode_maps(const torch::Tensor& network_values, const MapEncoding& e) {
  // ±1 is the training maps' largest |value|. The linear path's output has
  // no tanh, and beyond ±1 asinh's inverse grows exponentially (measured on
  // train.yaml's test predictions: 0.27 cm inside the mask where the truth
  // had 0.06, up to 436 cm outside it, which the vertices next to the mask
  // border sample): nothing decodes deeper than the deepest training furrow.
  const torch::Tensor u = network_values.clamp(-1, 1);
  if (e.kind == "asinh") return e.knee * torch::sinh(u * std::asinh(e.range / e.knee));
  return u * e.range;
}

torch::Tensor masks_tensor(const MapSet& m) {
  const int64_t n = int64_t(m.count()), s = m.size;
  if (m.masks.empty()) return torch::ones({n, 1, s, s});
  return torch::from_blob(const_cast<uint8_t*>(m.masks.data()), {n, 1, s, s}, torch::kUInt8).ne(0).to(torch::kFloat);
}

}  // namespace furrow

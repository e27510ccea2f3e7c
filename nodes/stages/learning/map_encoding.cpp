#include "nodes/stages/learning/map_encoding.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace furrow {

double MapEncoding::encode(double v) const {
  if (kind == "asinh") return std::asinh(v / knee) / std::asinh(range / knee);
  return v / range;
}

double MapEncoding::decode(double network_value) const {
  const double u = std::clamp(network_value, -1.0, 1.0);  // the training range, as decode_maps
  if (kind == "asinh") return knee * std::sinh(u * std::asinh(range / knee));
  return u * range;
}

MapEncoding fit_map_encoding(const MapSource& m, const std::string& kind, double range, double knee) {
  if (kind != "linear" && kind != "asinh") throw std::invalid_argument("map encoding '" + kind + "' is neither 'linear' nor 'asinh'");
  double largest = 0, sq = 0;
  size_t n = 0;
  const size_t t = size_t(m.size()) * size_t(m.size());
  std::vector<float> values(t);
  std::vector<uint8_t> mask(t);
  for (size_t k = 0; k < m.count(); ++k) {
    m.read(k, values.data(), mask.data());
    for (size_t i = 0; i < t; ++i)
      if (mask[i]) {
        const double v = std::abs(double(values[i]));
        largest = std::max(largest, v), sq += v * v, ++n;
      }
  }
  MapEncoding e;
  e.kind = kind;
  e.range = range > 0 ? range : largest > 0 ? largest : 1.0;
  const double rms = n ? std::sqrt(sq / double(n)) : 0.0;
  e.knee = knee > 0 ? knee : rms > 0 ? rms : e.range;
  return e;
}

MapEncoding fit_map_encoding(const MapSet& m, const std::string& kind, double range, double knee) {
  return fit_map_encoding(MapSetSource(m), kind, range, knee);
}

}  // namespace furrow

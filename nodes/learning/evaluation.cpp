#include "nodes/learning/evaluation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace furrow {

ErrorStats map_errors(const MapSet& truth, const std::vector<float>& predicted, std::vector<float>* error_maps) {
  if (predicted.size() != truth.values.size())
    throw std::invalid_argument("map_errors: " + std::to_string(predicted.size()) + " predicted texels for " +
                                std::to_string(truth.values.size()) + " true ones");
  std::vector<double> d;
  d.reserve(truth.values.size());
  if (error_maps) error_maps->assign(truth.values.size(), 0.f);
  for (size_t i = 0; i < truth.values.size(); ++i) {
    if (!truth.masks.empty() && !truth.masks[i]) continue;
    const double e = std::abs(double(predicted[i]) - double(truth.values[i]));
    d.push_back(e);
    if (error_maps) (*error_maps)[i] = float(e);
  }
  ErrorStats s;
  s.texels = d.size();
  if (d.empty()) return s;
  double sum = 0, sq = 0;
  for (double e : d) sum += e, sq += e * e, s.max = std::max(s.max, e);
  s.mean = sum / double(d.size());
  s.sd = std::sqrt(std::max(0.0, sq / double(d.size()) - s.mean * s.mean));
  // The median: the middle element, or the mean of the two middle ones.
  const size_t mid = d.size() / 2;
  std::nth_element(d.begin(), d.begin() + long(mid), d.end());
  s.median = d[mid];
  if (d.size() % 2 == 0) s.median = 0.5 * (s.median + *std::max_element(d.begin(), d.begin() + long(mid)));
  return s;
}

}  // namespace furrow

#include "nodes/stages/learning/evaluation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace furrow {

namespace {
constexpr double kLowestDecade = -12, kHighestDecade = 4, kBinsPerDecade = 10000;
constexpr size_t kBins = size_t((kHighestDecade - kLowestDecade) * kBinsPerDecade) + 1;

size_t bin_of(double e) {
  if (!(e >= std::pow(10.0, kLowestDecade))) return 0;
  const double b = (std::log10(e) - kLowestDecade) * kBinsPerDecade;
  return std::min(kBins - 1, size_t(b) + 1);
}
// The geometric middle of bin b (b ≥ 1).
double bin_value(size_t b) { return std::pow(10.0, kLowestDecade + (double(b - 1) + 0.5) / kBinsPerDecade); }
}  // namespace

ErrorAccumulator::ErrorAccumulator() : bins_(kBins, 0) {}

void ErrorAccumulator::add(const float* truth, const float* predicted, const uint8_t* mask, size_t texels, float* error_map) {
  for (size_t i = 0; i < texels; ++i) {
    if (mask && !mask[i]) {
      if (error_map) error_map[i] = 0.f;
      continue;
    }
    const double e = std::abs(double(predicted[i]) - double(truth[i]));
    if (error_map) error_map[i] = float(e);
    ++bins_[bin_of(e)];
    ++count_, sum_ += e, sq_ += e * e, max_ = std::max(max_, e);
  }
}

ErrorStats ErrorAccumulator::result() const {
  ErrorStats s;
  s.texels = size_t(count_);
  if (count_ == 0) return s;
  s.mean = sum_ / double(count_);
  s.sd = std::sqrt(std::max(0.0, sq_ / double(count_) - s.mean * s.mean));
  s.max = max_;
  // The middle element, or the mean of the two middle ones, each read off
  // the bin it falls in.
  auto element = [&](uint64_t rank) {
    uint64_t seen = 0;
    for (size_t b = 0; b < bins_.size(); ++b) {
      seen += bins_[b];
      if (seen > rank) return b == 0 ? 0.0 : std::min(bin_value(b), max_);
    }
    return max_;
  };
  const uint64_t mid = count_ / 2;
  s.median = count_ % 2 ? element(mid) : 0.5 * (element(mid - 1) + element(mid));
  return s;
}

ErrorStats map_errors(const MapSet& truth, const std::vector<float>& predicted, std::vector<float>* error_maps) {
  if (predicted.size() != truth.values.size())
    throw std::invalid_argument("map_errors: " + std::to_string(predicted.size()) + " predicted texels for " +
                                std::to_string(truth.values.size()) + " true ones");
  ErrorAccumulator a;
  if (error_maps) error_maps->assign(truth.values.size(), 0.f);
  a.add(truth.values.data(), predicted.data(), truth.masks.empty() ? nullptr : truth.masks.data(), truth.values.size(),
        error_maps ? error_maps->data() : nullptr);
  return a.result();
}

}  // namespace furrow

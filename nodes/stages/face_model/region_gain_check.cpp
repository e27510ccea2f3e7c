#include "nodes/stages/face_model/region_gain_check.h"

#include <cmath>
#include <stdexcept>

namespace furrow {

namespace {

// Weights are products of smoothsteps: exactly 1 in a core and 0 outside
// the band, up to rounding.
constexpr double kFull = 1 - 1e-9, kNone = 1e-9;

}  // namespace

RegionGainCheck check_region_gain(const FaceRegions& regions, const std::vector<std::pair<std::string, double>>& gains,
                                  const Eigen::VectorXd& before, const Eigen::VectorXd& after) {
  const Eigen::Index V = regions.weights.rows();
  if (before.size() != V || after.size() != V)
    throw std::invalid_argument("region gain check: " + std::to_string(before.size()) + " values before, " +
                                std::to_string(after.size()) + " after, for " + std::to_string(V) + " vertices");
  std::vector<int> cols;
  std::vector<double> gain_of;
  for (const auto& [name, gain] : gains) {
    const int r = regions.index(name);
    if (r < 0) throw std::invalid_argument("region gain check: no face region '" + name + "'");
    if (gain == 1) continue;
    cols.push_back(r);
    gain_of.push_back(gain);
  }
  RegionGainCheck out;
  if (cols.empty()) return out;
  // A vertex is outside when no gained region reaches it, border band included.
  std::vector<bool> outside(size_t(V), true);
  for (Eigen::Index v = 0; v < V; ++v)
    for (int c : cols)
      if (regions.weights(v, c) > kNone) outside[size_t(v)] = false;
  double core_sum = 0;
  long core_count = 0;
  for (size_t k = 0; k < cols.size(); ++k) {
    double sb = 0, sa = 0;
    int n = 0;
    for (Eigen::Index v = 0; v < V; ++v) {
      if (regions.weights(v, cols[k]) < kFull) continue;
      bool alone = true;  // another gained region's band here would mix its gain in
      for (size_t j = 0; j < cols.size(); ++j)
        if (j != k && regions.weights(v, cols[j]) > kNone) alone = false;
      if (!alone) continue;
      sb += before[v] * before[v];
      sa += after[v] * after[v];
      ++n;
    }
    if (n == 0) throw std::invalid_argument("region gain check: region '" + regions.names[size_t(cols[k])] + "' has no core vertex");
    RegionScaling s;
    s.region = regions.names[size_t(cols[k])];
    s.gain = gain_of[k];
    s.core_vertices = n;
    s.ratio = sb > 0 ? std::sqrt(sa / sb) : 0;
    s.error = s.gain > 0 ? std::abs(s.ratio / s.gain - 1) : s.ratio;
    out.gain_error = std::max(out.gain_error, s.error);
    out.regions.push_back(s);
    core_sum += sb;
    core_count += n;
  }
  if (core_sum <= 0) throw std::invalid_argument("region gain check: the values are zero in every gained region's core");
  double change = 0;
  for (Eigen::Index v = 0; v < V; ++v)
    if (outside[size_t(v)]) change += (after[v] - before[v]) * (after[v] - before[v]), ++out.outside_vertices;
  if (out.outside_vertices == 0) throw std::invalid_argument("region gain check: every vertex lies in a gained region or its band");
  out.leakage = std::sqrt(change / out.outside_vertices) / std::sqrt(core_sum / double(core_count));
  return out;
}

}  // namespace furrow

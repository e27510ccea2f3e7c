#include "nodes/stages/face_model/region_comparison.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace furrow {

int RegionComparison::index(const std::string& name) const {
  const auto it = std::find(regions.begin(), regions.end(), name);
  return it == regions.end() ? -1 : int(it - regions.begin());
}

RegionComparison compare_by_region(const Eigen::VectorXd& e, const Eigen::VectorXd& t, const FaceRegions& r, double wrinkled_fraction) {
  if (e.size() != t.size() || e.size() != r.weights.rows())
    throw std::invalid_argument("compare_by_region: " + std::to_string(e.size()) + " result values, " + std::to_string(t.size()) +
                                " true ones, " + std::to_string(r.weights.rows()) + " region weights");
  RegionComparison c;
  c.regions = r.names;
  const Eigen::Index R = Eigen::Index(r.names.size());
  c.kept = c.rms = c.truth_rms = c.result_rms = Eigen::VectorXd::Zero(R);
  c.sum_et = c.sum_tt = c.sum_error_sq = c.sum_weight = Eigen::VectorXd::Zero(R);
  for (Eigen::Index k = 0; k < R; ++k) {
    const Eigen::VectorXd w = r.weights.col(k);
    const double sw = w.sum();
    if (sw <= 0) continue;
    const double tt = (w.array() * t.array().square()).sum(), et = (w.array() * e.array() * t.array()).sum();
    c.sum_et[k] = et, c.sum_tt[k] = tt, c.sum_weight[k] = sw;
    c.sum_error_sq[k] = (w.array() * (e - t).array().square()).sum();
    c.kept[k] = tt > 0 ? et / tt : 0.0;
    c.rms[k] = std::sqrt(c.sum_error_sq[k] / sw);
    c.truth_rms[k] = std::sqrt(tt / sw);
    c.result_rms[k] = std::sqrt((w.array() * e.array().square()).sum() / sw);
  }
  const double largest = R ? c.truth_rms.maxCoeff() : 0.0;
  c.wrinkled.assign(size_t(R), false);
  for (Eigen::Index k = 0; k < R; ++k) c.wrinkled[size_t(k)] = largest > 0 && c.truth_rms[k] >= wrinkled_fraction * largest;
  double in_sq = 0, out_sq = 0, truth_in_sq = 0, truth_out_sq = 0;
  long in_n = 0, out_n = 0;
  for (Eigen::Index v = 0; v < e.size(); ++v) {
    double inside = 0;
    for (Eigen::Index k = 0; k < R; ++k)
      if (c.wrinkled[size_t(k)]) inside = std::max(inside, r.weights(v, k));
    if (inside > 0.5) in_sq += e[v] * e[v], truth_in_sq += t[v] * t[v], ++in_n;
    else if (inside == 0) out_sq += e[v] * e[v], truth_out_sq += t[v] * t[v], ++out_n;
  }
  c.inside_rms = in_n ? std::sqrt(in_sq / double(in_n)) : 0.0;
  c.outside_rms = out_n ? std::sqrt(out_sq / double(out_n)) : 0.0;
  c.outside_ratio = c.inside_rms > 0 ? c.outside_rms / c.inside_rms : 0.0;
  c.truth_outside_ratio = truth_in_sq > 0 && out_n ? std::sqrt((truth_out_sq / double(out_n)) / (truth_in_sq / double(in_n))) : 0.0;
  return c;
}

std::vector<bool> wrinkled_vertices(const SurfaceLowPass& local, const Eigen::VectorXd& field, double fraction) {
  const Eigen::VectorXd energy = local.apply(field.array().square().matrix());
  const double largest = energy.size() ? energy.maxCoeff() : 0.0;
  std::vector<bool> inside(size_t(field.size()), false);
  for (Eigen::Index v = 0; v < field.size(); ++v) inside[size_t(v)] = largest > 0 && energy[v] >= fraction * fraction * largest;
  return inside;
}

double outside_over_inside(const Eigen::VectorXd& values, const std::vector<bool>& inside) {
  if (size_t(values.size()) != inside.size())
    throw std::invalid_argument("outside_over_inside: " + std::to_string(values.size()) + " values, " + std::to_string(inside.size()) +
                                " inside flags");
  double in_sq = 0, out_sq = 0;
  long in_n = 0, out_n = 0;
  for (Eigen::Index v = 0; v < values.size(); ++v)
    if (inside[size_t(v)]) in_sq += values[v] * values[v], ++in_n;
    else out_sq += values[v] * values[v], ++out_n;
  if (!(in_sq > 0) || !out_n) return 0.0;
  return std::sqrt((out_sq / double(out_n)) / (in_sq / double(in_n)));
}

}  // namespace furrow

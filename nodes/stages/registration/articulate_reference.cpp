#include "nodes/stages/registration/articulate_reference.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/geometry/vertex_normals.h"

namespace furrow {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The reference vertices an articulation moves (a fifth of its largest
// displacement or more): where bending it can change the fit.
std::vector<int> moved_region(const Eigen::MatrixX3d& delta) {
  const Eigen::VectorXd moved = delta.rowwise().norm();
  const double largest = moved.maxCoeff();
  std::vector<int> region;
  if (largest <= 0) return region;
  for (Eigen::Index v = 0; v < moved.size(); ++v)
    if (moved[v] >= 0.2 * largest) region.push_back(int(v));
  return region;
}

// The face's vertices about a region of the reference: within r of the box
// that the region spans, placed by T, unbent and fully bent. The same
// vertices for every weight tried, so that agreements compare.
std::vector<int> face_window(const Eigen::MatrixX3d& reference_V, const Eigen::MatrixX3d& delta, const std::vector<int>& region,
                             const Eigen::MatrixX3d& target_V, const Similarity& T, double r) {
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(1e300), hi = -lo;
  for (int v : region)
    for (const Eigen::RowVector3d p : {Eigen::RowVector3d(reference_V.row(v)), Eigen::RowVector3d(reference_V.row(v) + delta.row(v))}) {
      const Eigen::RowVector3d q = T.apply(p.transpose()).transpose();
      lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    }
  lo.array() -= r, hi.array() += r;
  std::vector<int> window;
  for (Eigen::Index v = 0; v < target_V.rows(); ++v)
    if ((target_V.row(v).array() >= lo.array()).all() && (target_V.row(v).array() <= hi.array()).all()) window.push_back(int(v));
  return window;
}

// How well the placed reference and the face agree about `region`, both
// ways, 0 to 1: each region vertex counts 1 - (d / r)^2 where the face's
// closest compatible point is within r; each face vertex of `window` counts
// the same against the reference's surface, nothing beyond its border. One
// way alone is lopsided: an open eye's lids lie near a closed one's, but a
// closed eye spans an open one's hole.
double region_agreement(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& bent, const std::vector<int>& region,
                        const std::vector<int>& window, const Eigen::MatrixX3d& target_V, const Eigen::MatrixX3d& target_N,
                        const SurfaceLocator& target, const Similarity& T, double r, double min_cos) {
  Eigen::MatrixX3d placed(bent.rows(), 3);
  for (Eigen::Index v = 0; v < bent.rows(); ++v) placed.row(v) = T.apply(bent.row(v).transpose()).transpose();
  const Eigen::MatrixX3d N = vertex_normals(F, placed);
  auto soft = [&](bool on, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double d = on ? (a - b).norm() / r : 2;
    return d < 1 ? 1 - d * d : 0.0;
  };
  double sum = 0;
  for (int v : region) {
    const SurfacePoint s = target.closest_compatible(placed.row(v).transpose(), N.row(v).transpose(), min_cos);
    sum += soft(s.found() && !s.beyond_border, s.point, placed.row(v).transpose());
  }
  const SurfaceLocator reference(F, placed);
  for (int v : window) {
    const SurfacePoint s = reference.closest_compatible(target_V.row(v).transpose(), target_N.row(v).transpose(), min_cos);
    sum += soft(s.found() && !s.beyond_border, s.point, target_V.row(v).transpose());
  }
  const size_t count = region.size() + window.size();
  return count ? sum / double(count) : 0;
}

}  // namespace

ArticulatedReference articulate_reference(const Eigen::MatrixX3i& reference_F, const Eigen::MatrixX3d& reference_V,
                                          const std::vector<ReferenceArticulation>& articulations, const Eigen::MatrixX3i& target_F,
                                          const Eigen::MatrixX3d& target_V, const SurfaceLocator& target,
                                          const UnmarkedAlignment& found, const UnmarkedAlignmentOptions& options) {
  for (const ReferenceArticulation& a : articulations)
    if (a.delta.rows() != reference_V.rows())
      throw std::invalid_argument(fmt::format("articulate_reference: '{}' moves {} vertices of a reference of {}", a.name,
                                              a.delta.rows(), reference_V.rows()));
  const Eigen::MatrixX3d target_N = vertex_normals(target_F, target_V);
  const double diagonal = (reference_V.colwise().maxCoeff() - reference_V.colwise().minCoeff()).norm();
  const double min_cos = std::cos(options.max_normal_angle * kPi / 180);
  ArticulatedReference out;
  out.positions = reference_V;
  out.weights.assign(articulations.size(), 0.0);
  out.alignment = found;
  for (size_t i = 0; i < articulations.size(); ++i) {
    const std::vector<int> region = moved_region(articulations[i].delta);
    if (region.empty()) continue;
    const double r = options.fit_distance * diagonal * out.alignment.transform.scale;  // target units
    const std::vector<int> window =
        face_window(out.positions, articulations[i].delta, region, target_V, out.alignment.transform, r);
    auto agreement = [&](const Eigen::MatrixX3d& bent, const Similarity& T) {
      return region_agreement(reference_F, bent, region, window, target_V, target_N, target, T, r, min_cos);
    };
    const double unbent = agreement(out.positions, out.alignment.transform);
    double best = unbent, best_w = 0;
    Eigen::MatrixX3d best_positions;
    UnmarkedAlignment best_alignment;
    // Coarse steps first, then halfway to the best one's neighbours: a
    // jaw's opening to an eighth of its range (a few millimetres at the
    // chin), which the registration after closes.
    auto attempt = [&](double w) {
      if (w <= 0 || w > 1) return;
      const Eigen::MatrixX3d bent = out.positions + w * articulations[i].delta;
      const UnmarkedAlignment refined = refine_unmarked(reference_F, bent, target, out.alignment.transform, options);
      if (refined.inner_fit < out.alignment.inner_fit - kArticulationMargin) return;  // the rest of the face fits worse
      const double a = agreement(bent, refined.transform);
      if (a > best) best = a, best_w = w, best_positions = bent, best_alignment = refined;
    };
    for (double w : {0.25, 0.5, 0.75, 1.0}) attempt(w);
    if (best_w > 0) {
      const double coarse = best_w;
      attempt(coarse - 0.125);
      attempt(coarse + 0.125);
    }
    if (best_w > 0 && best > unbent + kArticulationMargin) {
      out.positions = std::move(best_positions);
      out.alignment = best_alignment;
      out.alignment.starts = found.starts, out.alignment.runner_up_fit = found.runner_up_fit;
      out.weights[i] = best_w;
    }
  }
  return out;
}

}  // namespace furrow

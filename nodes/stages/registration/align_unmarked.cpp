#include "nodes/stages/registration/align_unmarked.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "base/geometry/box_rotations.h"
#include "base/geometry/vertex_normals.h"
#include "base/geometry/surface_locator.h"
#include "base/geometry/unit_ratio.h"

namespace furrow {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct PrincipalFrame {
  Eigen::Vector3d centroid;
  Eigen::Matrix3d axes;  // columns: largest spread first; a rotation
  double spread2 = 0;    // mean squared distance from the centroid
};

PrincipalFrame principal_frame(const Eigen::MatrixX3d& V) {
  PrincipalFrame f;
  f.centroid = V.colwise().mean().transpose();
  const Eigen::MatrixX3d centred = V.rowwise() - f.centroid.transpose();
  const Eigen::Matrix3d C = centred.transpose() * centred / double(V.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  for (int k = 0; k < 3; ++k) f.axes.col(k) = eig.eigenvectors().col(2 - k);
  if (f.axes.determinant() < 0) f.axes.col(2) *= -1;
  f.spread2 = C.trace();
  return f;
}

struct Samples {
  Eigen::Matrix3Xd points, normals;
  Eigen::Vector3d facing = Eigen::Vector3d::Zero();  // mean unit normal (a face's looking direction)
  double diagonal = 1;
};

Samples sample_source(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const UnmarkedAlignmentOptions& o, bool focused) {
  const Eigen::MatrixX3d N = vertex_normals(F, V);
  std::vector<Eigen::Index> region;
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  double reach2 = std::numeric_limits<double>::infinity();
  if (focused) {
    for (int v : o.focus) {
      if (v < 0 || v >= V.rows()) throw std::invalid_argument(fmt::format("align_unmarked: focus vertex {} is not one of the {}", v, V.rows()));
      centre += V.row(v);
    }
    centre /= double(o.focus.size());
    double far = 0;
    for (int v : o.focus) far = std::max(far, (V.row(v) - centre).norm());
    reach2 = std::pow(o.focus_reach * far, 2);
  }
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (N.row(v).squaredNorm() > 0 && (V.row(v) - centre).squaredNorm() <= reach2) region.push_back(v);
  const size_t stride = std::max<size_t>(1, region.size() / size_t(std::max(o.samples, 1)));
  std::vector<Eigen::Index> keep;
  for (size_t i = 0; i < region.size(); i += stride) keep.push_back(region[i]);
  Samples s;
  s.points.resize(3, Eigen::Index(keep.size()));
  s.normals.resize(3, Eigen::Index(keep.size()));
  for (size_t i = 0; i < keep.size(); ++i) s.points.col(Eigen::Index(i)) = V.row(keep[i]).transpose(), s.normals.col(Eigen::Index(i)) = N.row(keep[i]).transpose();
  s.facing = N.colwise().sum().transpose();
  s.facing = s.facing.norm() > 1e-9 ? s.facing.normalized() : Eigen::Vector3d::Zero();
  s.diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  return s;
}

// Where to put the scaled, turned source: its front (the extreme along its
// facing direction d) on the target's extreme along d, and sideways centred
// on the target's cap of the source's depth there.
Eigen::Vector3d placement(const Samples& s, const Eigen::MatrixX3d& target_V, double scale, const Eigen::Matrix3d& R,
                          const Eigen::Vector3d& target_centroid) {
  const Eigen::Matrix3Xd Y = scale * R * s.points;
  const Eigen::Vector3d y_mean = Y.rowwise().mean();
  if (s.facing.isZero()) return target_centroid - y_mean;
  const Eigen::Vector3d d = R * s.facing;
  const Eigen::VectorXd ys = Y.transpose() * d;
  const Eigen::VectorXd ts = target_V * d;
  const double h_s = ys.maxCoeff(), depth = h_s - ys.minCoeff(), h_t = ts.maxCoeff();
  Eigen::Vector3d cap = Eigen::Vector3d::Zero();
  int n = 0;
  for (Eigen::Index v = 0; v < target_V.rows(); ++v)
    if (ts[v] >= h_t - depth) cap += target_V.row(v).transpose(), ++n;
  cap /= std::max(n, 1);
  const Eigen::Matrix3d sideways = Eigen::Matrix3d::Identity() - d * d.transpose();
  return sideways * (cap - y_mean) + d * (h_t - h_s);
}

struct Attempt {
  Similarity transform;
  double fit = 0, fit_rms = 0;
  double unit = 1;  // the change of units this start assumes (its scale's centre)
  bool alive = true;
};

class Icp {
 public:
  Icp(const Samples& s, const SurfaceLocator& target, const UnmarkedAlignmentOptions& o)
      : s_(s), target_(target), min_cos_(std::cos(o.max_normal_angle * kPi / 180)), fit_distance_(o.fit_distance * s.diagonal) {}

  // One step: closest compatible points, the far tail trimmed, Umeyama;
  // the scale kept within `scale_range` of the units' (a shape unlike the
  // reference's, more curved say, otherwise shrinks it onto a patch).
  void step(Attempt& a, double scale_range) const {
    std::vector<int> idx;
    std::vector<Eigen::Vector3d> hit;
    std::vector<double> dist;
    match(a.transform, idx, hit, dist);
    if (idx.size() < 10) { a.alive = false; return; }
    std::vector<double> sorted = dist;
    std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
    const double cut = std::max(2.5 * sorted[sorted.size() / 2], 1e-12);
    Eigen::Matrix3Xd src(3, Eigen::Index(idx.size())), dst(3, Eigen::Index(idx.size()));
    Eigen::Index n = 0;
    for (size_t i = 0; i < idx.size(); ++i)
      if (dist[i] <= cut) src.col(n) = s_.points.col(idx[i]), dst.col(n) = hit[i], ++n;
    if (n < 10) { a.alive = false; return; }
    const Eigen::Matrix3Xd from = src.leftCols(n), to = dst.leftCols(n);
    if (scale_range <= 1) {
      // Rigid at the scale it has: the source scaled first, Umeyama without scale.
      const double scale = a.transform.scale;
      a.transform = furrow::umeyama(scale * from, to, false);
      a.transform.scale = scale;
    } else {
      a.transform = furrow::umeyama(from, to, true);
      const double clamped = std::clamp(a.transform.scale, a.unit / scale_range, a.unit * scale_range);
      if (clamped != a.transform.scale) {
        // The best translation for that scale and rotation: the centroids matched.
        a.transform.scale = clamped;
        a.transform.translation = to.rowwise().mean() - clamped * a.transform.rotation * from.rowwise().mean();
      }
    }
  }

  // How many source samples lie on the target, in the source's units.
  void score(Attempt& a) const {
    std::vector<int> idx;
    std::vector<Eigen::Vector3d> hit;
    std::vector<double> dist;
    match(a.transform, idx, hit, dist);
    int in = 0;
    double sum2 = 0, soft = 0;
    for (double d : dist) {
      const double r = d / a.transform.scale / fit_distance_;
      if (r <= 1) ++in, sum2 += r * r * fit_distance_ * fit_distance_, soft += 1 - r * r;
    }
    a.fit = soft / double(s_.points.cols());
    a.fit_rms = in ? std::sqrt(sum2 / in) : 0;
  }

 private:
  void match(const Similarity& T, std::vector<int>& idx, std::vector<Eigen::Vector3d>& hit, std::vector<double>& dist) const {
    for (Eigen::Index i = 0; i < s_.points.cols(); ++i) {
      const Eigen::Vector3d q = T.apply(s_.points.col(i));
      const SurfacePoint sp = target_.closest_compatible(q, T.rotation * s_.normals.col(i), min_cos_);
      if (!sp.found() || sp.beyond_border) continue;
      idx.push_back(int(i)), hit.push_back(sp.point), dist.push_back((sp.point - q).norm());
    }
  }
  const Samples& s_;
  const SurfaceLocator& target_;
  double min_cos_, fit_distance_;
};

bool better(const Attempt& a, const Attempt& b) {
  if (a.fit != b.fit) return a.fit > b.fit;
  return a.fit_rms < b.fit_rms;
}

}  // namespace

namespace {

// Every start from `samples` (the whole source, or its inner face), coarse
// rigid ICP from each, the best few refined with the scale free; sorted,
// best first.
std::vector<Attempt> search(const Samples& s, const SurfaceLocator& target, const Eigen::MatrixX3d& target_V,
                            const PrincipalFrame& fs, const PrincipalFrame& ft, const std::vector<double>& units,
                            const UnmarkedAlignmentOptions& options) {
  const Icp icp(s, target, options);
  std::vector<Attempt> attempts;
  // The source's height along its up, for the starts on the target's top.
  const Eigen::VectorXd up_heights = s.points.transpose() * options.source_up;
  const double source_height = options.source_up.isZero() ? 0 : up_heights.maxCoeff() - up_heights.minCoeff();
  for (double unit : units)
    for (const Eigen::Matrix3d& G : box_rotations()) {
      const Eigen::Matrix3d R = ft.axes * G * fs.axes.transpose();
      std::vector<Eigen::Vector3d> places = {placement(s, target_V, unit, R, ft.centroid)};
      if (source_height > 0) {
        // The target's top along the turned source's up, about a face high.
        const Eigen::Vector3d u = R * options.source_up.normalized();
        const Eigen::VectorXd along = target_V * u;
        const double top = along.maxCoeff(), reach = 1.2 * unit * source_height;
        std::vector<Eigen::Index> rows;
        for (Eigen::Index v = 0; v < target_V.rows(); ++v)
          if (along[v] >= top - reach) rows.push_back(v);
        if (rows.size() >= 3 && rows.size() < size_t(target_V.rows())) {
          Eigen::MatrixX3d top_part(Eigen::Index(rows.size()), 3);
          for (size_t i = 0; i < rows.size(); ++i) top_part.row(Eigen::Index(i)) = target_V.row(rows[i]);
          places.push_back(placement(s, top_part, unit, R, top_part.colwise().mean().transpose()));
        }
      }
      for (const Eigen::Vector3d& t : places) {
        Attempt a;
        a.unit = a.transform.scale = unit;
        a.transform.rotation = R;
        a.transform.translation = t;
        for (int it = 0; it < options.coarse_iterations && a.alive; ++it) icp.step(a, 1);
        if (a.alive) icp.score(a);
        attempts.push_back(a);
      }
    }
  std::sort(attempts.begin(), attempts.end(), better);
  const size_t finalists = std::min(attempts.size(), size_t(std::max(options.finalists, 1)));
  for (size_t k = 0; k < finalists; ++k) {
    for (int it = 0; it < options.fine_iterations && attempts[k].alive; ++it) icp.step(attempts[k], options.scale_range);
    if (attempts[k].alive) icp.score(attempts[k]);
  }
  std::sort(attempts.begin(), attempts.begin() + long(finalists), better);
  return attempts;
}

// `a` refined by `refine` (the focus region's samples) with the scale free;
// scored over the whole source by `whole`; returns its fit over the focus
// region (-1 where the ICP lost the target).
double refine_on(const Icp& refine, const Icp& whole, Attempt& a, const UnmarkedAlignmentOptions& options) {
  for (int it = 0; it < options.fine_iterations && a.alive; ++it) refine.step(a, options.scale_range);
  if (!a.alive) return -1;
  Attempt scored = a;
  refine.score(scored);
  whole.score(a);
  return scored.fit;
}

}  // namespace

UnmarkedAlignment align_unmarked(const Eigen::MatrixX3i& source_F, const Eigen::MatrixX3d& source_V, const Eigen::MatrixX3i& target_F,
                                 const Eigen::MatrixX3d& target_V, const UnmarkedAlignmentOptions& options) {
  if (source_F.rows() == 0 || target_F.rows() == 0) throw std::invalid_argument("align_unmarked: a mesh has no triangles");
  const Samples s = sample_source(source_F, source_V, options, false);
  const SurfaceLocator target(target_F, target_V);
  const PrincipalFrame fs = principal_frame(source_V), ft = principal_frame(target_V);
  // The scales to start from: the change of units the spreads suggest,
  // taking the target as a face like the source or as a whole head (whose
  // spread is about 1.5 times its face's): a face and a head in one unit
  // both give 1, a head in mm 10 (its spread ratio, 15, is no unit change).
  const double spread_ratio = std::sqrt(ft.spread2 / std::max(fs.spread2, 1e-300));
  std::vector<double> units = {unit_ratio(spread_ratio).ratio};
  if (const double as_head = unit_ratio(spread_ratio / 1.5).ratio; std::abs(as_head / units[0] - 1) > 0.01) units.push_back(as_head);
  std::vector<Attempt> attempts = search(s, target, target_V, fs, ft, units, options);
  const Icp icp(s, target, options);
  double inner_fit = -1;
  // The winner refined on the inner face alone, where faces differ least
  // (a forehead's slope or a chin otherwise tilts it further); and a second
  // search on the inner face alone from every start, for a target whose
  // surroundings the source's outer parts would fit wrongly (ears and a neck
  // pulled onto a bust's shoulders), its winner refined alike. The one whose
  // whole source then fits better wins: an inner face alone also fits
  // places that are no face (a procedural reference's, on ICT's face, 11 cm
  // off at an inner fit of 0.77 where the right place has 0.71).
  if (!options.focus.empty() && attempts[0].alive) {
    const Samples inner = sample_source(source_F, source_V, options, true);
    const Icp refine(inner, target, options);
    Attempt whole_best = attempts[0];
    const double whole_inner = refine_on(refine, icp, whole_best, options);
    const std::vector<Attempt> inner_attempts = search(inner, target, target_V, fs, ft, units, options);
    Attempt inner_best = inner_attempts[0];
    const double inner_inner = inner_best.alive ? refine_on(refine, icp, inner_best, options) : -1.0;
    if (inner_best.alive && (!whole_best.alive || inner_best.fit > whole_best.fit)) {
      attempts.insert(attempts.begin(), inner_best);
      inner_fit = inner_inner;
    } else {
      attempts[0] = whole_best;
      inner_fit = whole_inner;
    }
  }
  UnmarkedAlignment out;
  out.transform = attempts[0].transform;
  out.fit = attempts[0].fit;
  out.inner_fit = inner_fit < 0 ? attempts[0].fit : inner_fit;
  out.fit_rms = attempts[0].fit_rms;
  out.starts = int(attempts.size());
  // The best start that put the source somewhere else: how clear the choice was.
  auto apart = [&](const Similarity& a, const Similarity& b) {
    double sum2 = 0;
    for (Eigen::Index i = 0; i < s.points.cols(); ++i) sum2 += (a.apply(s.points.col(i)) - b.apply(s.points.col(i))).squaredNorm();
    return std::sqrt(sum2 / double(s.points.cols())) / out.transform.scale > 0.1 * s.diagonal;
  };
  for (size_t k = 1; k < attempts.size(); ++k)
    if (apart(attempts[k].transform, out.transform)) { out.runner_up_fit = attempts[k].fit; break; }
  return out;
}

UnmarkedAlignment refine_unmarked(const Eigen::MatrixX3i& source_F, const Eigen::MatrixX3d& source_V, const SurfaceLocator& target,
                                  const Similarity& start, const UnmarkedAlignmentOptions& options) {
  if (source_F.rows() == 0) throw std::invalid_argument("refine_unmarked: the source has no triangles");
  const Samples s = sample_source(source_F, source_V, options, false);
  const Samples inner = sample_source(source_F, source_V, options, !options.focus.empty());
  const Icp whole(s, target, options), refine(inner, target, options);
  Attempt a;
  a.transform = start;
  // The scale stays within `scale_range` of where it starts: the search
  // already chose the change of units.
  a.unit = start.scale;
  UnmarkedAlignment out;
  out.inner_fit = refine_on(refine, whole, a, options);
  out.transform = a.transform;
  out.fit = a.alive ? a.fit : 0;
  out.fit_rms = a.fit_rms;
  out.starts = 1;
  return out;
}

}  // namespace furrow

#include "nodes/stages/bilinear/fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "base/geometry/mesh_arrays.h"

namespace furrow {

double stacked_rms_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size() || a.size() % 3) throw std::invalid_argument("rms_distance: sizes differ");
  if (a.size() == 0) return 0;
  return std::sqrt((a - b).squaredNorm() / double(a.size() / 3));
}

double rms_distance(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  if (a.rows() != b.rows()) throw std::invalid_argument("rms_distance: sizes differ");
  return stacked_rms_distance(stacked_of(a), stacked_of(b));  // one summation order for both layouts
}

namespace {

// Rows (3 per marker) of a stacked-xyz vector or matrix.
std::vector<Eigen::Index> marker_rows(const std::vector<int>& markers, int vertices) {
  std::vector<Eigen::Index> rows;
  if (markers.empty()) {
    for (Eigen::Index r = 0; r < 3 * Eigen::Index(vertices); ++r) rows.push_back(r);
    return rows;
  }
  for (int m : markers) {
    if (m < 0 || m >= vertices) throw std::invalid_argument("fit: marker vertex " + std::to_string(m) + " is out of range");
    for (int c = 0; c < 3; ++c) rows.push_back(3 * Eigen::Index(m) + c);
  }
  return rows;
}

Eigen::Matrix3Xd as_points(const Eigen::VectorXd& stacked) {
  return Eigen::Map<const Eigen::Matrix3Xd>(stacked.data(), 3, stacked.size() / 3);
}

// Least squares by QR with every column scaled to unit norm first: the
// core's components differ in energy by many orders of magnitude, and an
// unscaled rank-revealing QR would drop the small ones as "zero".
Eigen::VectorXd scaled_qr_solve(Eigen::MatrixXd A, const Eigen::VectorXd& b) {
  Eigen::VectorXd norms = A.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    if (norms[j] <= 0) norms[j] = 1;
    A.col(j) /= norms[j];
  }
  return (A.colPivHouseholderQr().solve(b).array() / norms.array()).matrix();
}

// argmin ‖A w − b‖² + λ·‖(w − μ)/σ‖².
Eigen::VectorXd regularized_solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& mean,
                                  const Eigen::VectorXd& sd, double lambda) {
  // Solved as the augmented system [A; √w·I] w = [b; √w·μ] by QR: the normal
  // equations would square the (large) condition number of the core.
  const Eigen::Index k = A.cols(), m = A.rows();
  Eigen::MatrixXd aug(m + k, k);
  Eigen::VectorXd rhs(m + k);
  aug.topRows(m) = A;
  rhs.head(m) = b;
  aug.bottomRows(k).setZero();
  for (Eigen::Index j = 0; j < k; ++j) {
    const double w = std::sqrt(lambda) / sd[j];
    aug(m + j, j) = w;
    rhs[m + j] = w * mean[j];
  }
  return scaled_qr_solve(aug, rhs);
}

void prior(const Eigen::MatrixXd& rows, Eigen::VectorXd& mean, Eigen::VectorXd& sd) {
  mean = rows.colwise().mean().transpose();
  sd.resize(rows.cols());
  for (Eigen::Index k = 0; k < rows.cols(); ++k) {
    const double v = rows.rows() > 1 ? (rows.col(k).array() - mean[k]).square().sum() / double(rows.rows() - 1) : 1.0;
    sd[k] = std::sqrt(v);
  }
  // A component all training faces share (the first is close to the mean
  // face) has almost no spread; flooring the spread keeps the prior from
  // pinning it.
  const double floor = 0.1 * (sd.size() ? sd.maxCoeff() : 1.0);
  for (Eigen::Index k = 0; k < sd.size(); ++k) sd[k] = std::max({sd[k], floor, 1e-12});
}


double identity_lambda(const FitOptions& o) { return o.identity_prior * o.marker_noise * o.marker_noise; }
double expression_lambda(const FitOptions& o) { return o.expression_prior * o.marker_noise * o.marker_noise; }

// One Levenberg-Marquardt step on (w_id, w_exp) jointly; adapts `damping`.
void joint_step(const BilinearModel& m, const Eigen::VectorXd& b, const Eigen::VectorXd& mi, const Eigen::VectorXd& si,
                const Eigen::VectorXd& me, const Eigen::VectorXd& se, const FitOptions& o, Eigen::VectorXd& wi,
                Eigen::VectorXd& we, double& damping) {
  const Eigen::Index ki = wi.size(), ke = we.size();
  Eigen::MatrixXd J(b.size(), ki + ke);
  J.leftCols(ki) = m.with_expression(we);
  J.rightCols(ke) = m.with_identity(wi);
  const Eigen::VectorXd r = J.leftCols(ki) * wi - b;
  Eigen::MatrixXd H = J.transpose() * J;
  Eigen::VectorXd reg(ki + ke);
  reg.head(ki) = identity_lambda(o) * si.array().square().inverse();
  reg.tail(ke) = expression_lambda(o) * se.array().square().inverse();
  H.diagonal() += reg;
  auto cost = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& c) {
    return (m.evaluate(a, c) - b).squaredNorm() + (reg.head(ki).cwiseProduct((a - mi).cwiseAbs2())).sum() +
           (reg.tail(ke).cwiseProduct((c - me).cwiseAbs2())).sum();
  };
  const double before = cost(wi, we);
  for (int tries = 0; tries < 10; ++tries) {
    // Augmented least squares (QR) for the damped step, as in regularized_solve.
    const Eigen::Index n = ki + ke, mm = J.rows();
    Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(mm + n, n);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(mm + n);
    aug.topRows(mm) = J;
    rhs.head(mm) = -r;
    Eigen::VectorXd x(n);
    x << wi - mi, we - me;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double w = std::sqrt(reg[j] + damping * H(j, j));
      aug(mm + j, j) = w;
      rhs[mm + j] = reg[j] > 0 ? -reg[j] * x[j] / w : 0.0;
    }
    const Eigen::VectorXd step = scaled_qr_solve(aug, rhs);
    const Eigen::VectorXd ni = wi + step.head(ki), ne = we + step.tail(ke);
    if (cost(ni, ne) < before) {
      wi = ni, we = ne;
      damping = std::max(damping / 3, 1e-12);
      return;
    }
    damping *= 4;
  }
}

}  // namespace

namespace {

// What every fit of one model with one set of options shares: the fitted
// rows of the core (only those matter, so each iteration costs
// O(markers · K_id · K_exp) rather than O(vertices · ...)) and the priors.
struct FitSetup {
  std::vector<Eigen::Index> rows;
  BilinearModel sub;
  Eigen::VectorXd mu_id, sd_id, mu_exp, sd_exp;
  FitSetup(const BilinearModel& model, const FitOptions& o) : rows(marker_rows(o.markers, model.vertices)) {
    prior(model.u_id, mu_id, sd_id);
    prior(model.u_exp, mu_exp, sd_exp);
    sub.vertices = int(rows.size() / 3);
    sub.core.resize(Eigen::Index(rows.size()), model.core.cols());
    for (size_t i = 0; i < rows.size(); ++i) sub.core.row(Eigen::Index(i)) = model.core.row(rows[i]);
    sub.u_id = model.u_id, sub.u_exp = model.u_exp;
  }
  // The target's marker coordinates, stacked like the sub-model's core rows.
  Eigen::VectorXd pick(const BilinearModel& model, const Eigen::MatrixX3d& target) const {
    if (target.rows() != Eigen::Index(model.vertices))
      throw std::invalid_argument("fit: the target has " + std::to_string(target.rows()) + " vertices, the model " +
                                  std::to_string(model.vertices));
    if (!target.allFinite()) throw std::invalid_argument("fit: the target has NaN or Inf coordinates");
    Eigen::VectorXd out(Eigen::Index(rows.size()));
    for (size_t i = 0; i < rows.size(); ++i) out[Eigen::Index(i)] = target(rows[i] / 3, rows[i] % 3);
    return out;
  }
  // The target's markers moved by the similarity onto the model's current face.
  Eigen::VectorXd align(const Eigen::VectorXd& target_markers, FitResult& res, const FitOptions& o) const {
    if (!o.rigid) return target_markers;
    res.target_to_model = umeyama(as_points(target_markers), as_points(sub.evaluate(res.w_id, res.w_exp)), o.with_scale);
    Eigen::Matrix3Xd p = as_points(target_markers);
    for (Eigen::Index c = 0; c < p.cols(); ++c) p.col(c) = res.target_to_model.apply(p.col(c));
    return Eigen::Map<Eigen::VectorXd>(p.data(), p.size());
  }
};

}  // namespace

namespace {

// The model's one ambiguity: (s·w_id, w_exp/s) is the same face. Pinned
// where the training faces pin it: the first expression component, which
// every expression of them shares (their common part: 0.41 ± 0.01 over the
// small test model's six), is the neutral's. Otherwise a fit from its own
// start drifts in s, and the neutral face of its identity (w_exp the
// neutral's) came out 1.2 cm from the face at rest; the WEN, which takes
// both vectors, saw the same face under another s.
void pin_scale(const BilinearModel& model, FitResult& res) {
  const double target = model.u_exp(model.neutral_expression, 0);
  if (res.w_exp.size() == 0 || std::abs(res.w_exp[0]) < 1e-12 || std::abs(target) < 1e-12) return;
  const double s = res.w_exp[0] / target;
  res.w_id *= s;
  res.w_exp /= s;
}

// Both vectors from the target's markers (fit_bilinear's loop).
FitResult fit_both(const FitSetup& setup, const BilinearModel& model, const Eigen::VectorXd& target_markers, const FitOptions& o) {
  const BilinearModel& sub = setup.sub;
  FitResult res;
  res.w_id = setup.mu_id;
  res.w_exp = model.u_exp.row(model.neutral_expression).transpose();
  double prev = INFINITY, damping = 1e-3;
  for (int it = 0; it < std::max(1, o.max_iterations); ++it) {
    const Eigen::VectorXd aligned = setup.align(target_markers, res, o);
    if (it == 0) {
      // Eq. 12 with the neutral expression, then Eq. 13 with that identity.
      res.w_id = regularized_solve(sub.with_expression(res.w_exp), aligned, setup.mu_id, setup.sd_id, identity_lambda(o));
      res.w_exp = regularized_solve(sub.with_identity(res.w_id), aligned, setup.mu_exp, setup.sd_exp, expression_lambda(o));
    } else {
      // Plain alternation converges slowly on bilinear models (each step
      // ignores how the other vector would move), so later iterations take
      // a joint damped Gauss-Newton step on both vectors of the same cost.
      joint_step(sub, aligned, setup.mu_id, setup.sd_id, setup.mu_exp, setup.sd_exp, o, res.w_id, res.w_exp, damping);
    }
    const double rms = stacked_rms_distance(sub.evaluate(res.w_id, res.w_exp), aligned);
    res.history.push_back(rms);
    res.iterations = it + 1;
    res.marker_rms = rms;
    if (rms == 0 || (it > 0 && prev - rms <= o.tolerance * prev)) break;
    prev = rms;
  }
  pin_scale(model, res);
  return res;
}

// Eq. 13 alone from `res` (its w_id fixed, its w_exp the start), at most
// `iterations` alternations of alignment and expression.
void fit_expression_from(const FitSetup& setup, const Eigen::VectorXd& target_markers, const FitOptions& o, FitResult& res,
                         int iterations) {
  double prev = INFINITY;
  res.history.clear();
  // Each alignment serves the error of one step and the solve of the next.
  Eigen::VectorXd aligned = setup.align(target_markers, res, o);
  for (int it = 0; it < std::max(1, iterations); ++it) {
    res.w_exp = regularized_solve(setup.sub.with_identity(res.w_id), aligned, setup.mu_exp, setup.sd_exp, expression_lambda(o));
    aligned = setup.align(target_markers, res, o);
    const double rms = stacked_rms_distance(setup.sub.evaluate(res.w_id, res.w_exp), aligned);
    res.history.push_back(rms);
    res.iterations = it + 1;
    res.marker_rms = rms;
    if (rms == 0 || (it > 0 && prev - rms <= o.tolerance * prev)) break;
    prev = rms;
  }
}

// The identity over all given frames at once (Eq. 12 with each frame's
// expression and alignment): each frame's rows reduced to its R and Qᵀb
// (one QR per frame), stacked, one prior for all.
Eigen::VectorXd solve_subject_identity(const FitSetup& setup, const std::vector<Eigen::VectorXd>& markers,
                                       std::vector<FitResult>& frames, const FitOptions& o) {
  const Eigen::Index k = setup.mu_id.size();
  Eigen::MatrixXd R(Eigen::Index(markers.size()) * k, k);
  Eigen::VectorXd c(Eigen::Index(markers.size()) * k);
  for (size_t f = 0; f < markers.size(); ++f) {
    const Eigen::MatrixXd A = setup.sub.with_expression(frames[f].w_exp);
    const Eigen::VectorXd b = setup.align(markers[f], frames[f], o);
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
    const Eigen::Index n = std::min(A.rows(), k);
    Eigen::MatrixXd r = Eigen::MatrixXd::Zero(k, k);
    r.topRows(n) = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
    Eigen::VectorXd qb = Eigen::VectorXd::Zero(k);
    qb.head(n) = (qr.householderQ().transpose() * b).head(n);
    R.middleRows(Eigen::Index(f) * k, k) = r;
    c.segment(Eigen::Index(f) * k, k) = qb;
  }
  return regularized_solve(R, c, setup.mu_id, setup.sd_id, identity_lambda(o));
}

// The subject's identity solved again on o.identity_markers (every vertex
// when empty) over its o.identity_frames most neutral frames (the smallest
// standardized expression; their markers' fit decides), alternating with
// those frames' expressions and alignments on the same vertices.
void refine_identity_on_the_whole_face(const BilinearModel& model, const std::vector<Eigen::MatrixX3d>& targets,
                                     const FitOptions& o, SubjectFit& out) {
  FitOptions all = o;
  all.markers = o.identity_markers;
  const FitSetup setup(model, all);
  const Eigen::VectorXd neutral = model.u_exp.row(model.neutral_expression).transpose();
  std::vector<std::pair<double, size_t>> order;  // (expression size, frame): ties to the earlier frame
  for (size_t f = 0; f < targets.size(); ++f)
    order.emplace_back(((out.frames[f].w_exp - neutral).array() / setup.sd_exp.array()).matrix().norm(), f);
  const size_t n = std::min(order.size(), size_t(o.identity_frames));
  std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(n), order.end());
  std::vector<Eigen::VectorXd> points;
  std::vector<FitResult> chosen;
  for (size_t i = 0; i < n; ++i) {
    points.push_back(setup.pick(model, targets[order[i].second]));
    chosen.push_back(out.frames[order[i].second]);
  }
  // The most neutral frame fitted on its own (both vectors, jointly: the
  // alternation below creeps along the model's gauge and, started from the
  // markers' identity, stopped 9 times further from the truth), as Eq. 12
  // fits a face at rest; further frames then refine that identity.
  chosen[0] = fit_both(setup, model, points[0], all);
  out.w_id = chosen[0].w_id;
  double prev = INFINITY;
  for (int it = 0; n > 1 && it < 10; ++it) {
    for (size_t i = 0; i < n; ++i) {
      chosen[i].w_id = out.w_id;
      fit_expression_from(setup, points[i], all, chosen[i], 2);
    }
    out.w_id = solve_subject_identity(setup, points, chosen, all);
    double sq = 0;
    for (size_t i = 0; i < n; ++i) {
      chosen[i].w_id = out.w_id;
      const double rms = stacked_rms_distance(setup.sub.evaluate(out.w_id, chosen[i].w_exp), setup.align(points[i], chosen[i], all));
      sq += rms * rms;
    }
    const double rms = std::sqrt(sq / double(n));
    if (rms == 0 || (it > 0 && prev - rms <= 1e-4 * prev)) break;
    prev = rms;
  }
}

}  // namespace

FitResult fit_bilinear(const BilinearModel& model, const Eigen::MatrixX3d& target, const FitOptions& o) {
  const FitSetup setup(model, o);
  return fit_both(setup, model, setup.pick(model, target), o);
}

FitResult fit_bilinear_expression(const BilinearModel& model, const Eigen::MatrixX3d& target, const Eigen::VectorXd& w_id,
                                  const FitOptions& o) {
  if (w_id.size() != model.u_id.cols())
    throw std::invalid_argument("fit: an identity of " + std::to_string(w_id.size()) + " weights for a model of " +
                                std::to_string(model.u_id.cols()));
  const FitSetup setup(model, o);
  FitResult res;
  res.w_id = w_id;
  res.w_exp = model.u_exp.row(model.neutral_expression).transpose();
  fit_expression_from(setup, setup.pick(model, target), o, res, o.max_iterations);
  return res;
}

SubjectFit fit_bilinear_subject(const BilinearModel& model, const std::vector<Eigen::MatrixX3d>& targets, const FitOptions& o) {
  if (targets.empty()) throw std::invalid_argument("fit: a subject with no frames");
  const FitSetup setup(model, o);
  const BilinearModel& sub = setup.sub;
  std::vector<Eigen::VectorXd> markers;
  for (const auto& t : targets) markers.push_back(setup.pick(model, t));
  SubjectFit out;
  out.frames.resize(targets.size());
  // Each frame's own fit: the start, and what one identity changes.
  double own_sq = 0;
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(model.u_id.cols());
  for (size_t f = 0; f < targets.size(); ++f) {
    out.frames[f] = fit_both(setup, model, markers[f], o);
    out.frame_identities.push_back(out.frames[f].w_id);
    own_sq += out.frames[f].marker_rms * out.frames[f].marker_rms;
    mean += out.frames[f].w_id / double(targets.size());
  }
  out.frame_identity_marker_rms = std::sqrt(own_sq / double(targets.size()));
  out.w_id = mean;
  double prev = INFINITY;
  // The alternation creeps along the bilinear model's gauge (identity and
  // expression can trade a common scale, which only the priors pin): stop
  // when a round gains less than 1e-5 of the error, or after 30 rounds.
  const int rounds = std::min(std::max(1, o.max_iterations), 30);
  const double tolerance = std::max(o.tolerance, 1e-5);
  for (int it = 0; it < rounds; ++it) {
    // Expressions (and alignments) given the subject's identity: a couple of
    // alternations, warm-started, are enough between identity solves.
    for (size_t f = 0; f < targets.size(); ++f) {
      out.frames[f].w_id = out.w_id;
      fit_expression_from(setup, markers[f], o, out.frames[f], 2);
    }
    out.w_id = solve_subject_identity(setup, markers, out.frames, o);
    double sq = 0;
    for (size_t f = 0; f < targets.size(); ++f) {
      out.frames[f].w_id = out.w_id;
      const double rms = stacked_rms_distance(sub.evaluate(out.w_id, out.frames[f].w_exp), setup.align(markers[f], out.frames[f], o));
      sq += rms * rms;
    }
    const double rms = std::sqrt(sq / double(targets.size()));
    out.iterations = it + 1;
    if (rms == 0 || (it > 0 && prev - rms <= tolerance * prev)) break;
    prev = rms;
  }
  if (o.identity_frames > 0) refine_identity_on_the_whole_face(model, targets, o, out);
  // The final expressions for the final identity.
  double sq = 0;
  for (size_t f = 0; f < targets.size(); ++f) {
    out.frames[f].w_id = out.w_id;
    fit_expression_from(setup, markers[f], o, out.frames[f], o.max_iterations);
    sq += out.frames[f].marker_rms * out.frames[f].marker_rms;
  }
  out.marker_rms = std::sqrt(sq / double(targets.size()));
  return out;
}

}  // namespace furrow

#include "nodes/bilinear/fit.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace furrow {

Similarity umeyama(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, bool with_scale) {
  if (src.cols() != dst.cols() || src.cols() < 3) throw std::invalid_argument("umeyama: needs at least 3 point pairs");
  const double n = double(src.cols());
  const Eigen::Vector3d ms = src.rowwise().mean(), md = dst.rowwise().mean();
  const Eigen::Matrix3Xd s = src.colwise() - ms, d = dst.colwise() - md;
  const Eigen::Matrix3d cov = d * s.transpose() / n;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;  // no reflections
  Similarity t;
  t.rotation = svd.matrixU() * S * svd.matrixV().transpose();
  const double var = s.squaredNorm() / n;
  t.scale = with_scale && var > 0 ? (svd.singularValues().asDiagonal() * S).trace() / var : 1.0;
  t.translation = md - t.scale * t.rotation * ms;
  return t;
}

double rms_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size() || a.size() % 3) throw std::invalid_argument("rms_distance: sizes differ");
  if (a.size() == 0) return 0;
  return std::sqrt((a - b).squaredNorm() / double(a.size() / 3));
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

FitResult fit_bilinear(const BilinearModel& model, const Eigen::VectorXd& target, const FitOptions& o) {
  if (target.size() != 3 * Eigen::Index(model.vertices))
    throw std::invalid_argument("fit: the target has " + std::to_string(target.size() / 3) + " vertices, the model " +
                                std::to_string(model.vertices));
  if (!target.allFinite()) throw std::invalid_argument("fit: the target has NaN or Inf coordinates");
  const auto rows = marker_rows(o.markers, model.vertices);
  const Eigen::Index m = Eigen::Index(rows.size());
  auto pick = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(m);
    for (Eigen::Index i = 0; i < m; ++i) out[i] = v[rows[size_t(i)]];
    return out;
  };
  auto pick_rows = [&](const Eigen::MatrixXd& a) {
    Eigen::MatrixXd out(m, a.cols());
    for (Eigen::Index i = 0; i < m; ++i) out.row(i) = a.row(rows[size_t(i)]);
    return out;
  };
  Eigen::VectorXd mu_id, sd_id, mu_exp, sd_exp;
  prior(model.u_id, mu_id, sd_id);
  prior(model.u_exp, mu_exp, sd_exp);
  // Only the fitted rows of the core matter: cut them out once, so each
  // iteration costs O(markers · K_id · K_exp) rather than O(vertices · ...).
  BilinearModel sub;
  sub.vertices = int(m / 3);
  sub.core = pick_rows(model.core);
  sub.u_id = model.u_id, sub.u_exp = model.u_exp;

  FitResult res;
  res.w_id = mu_id;
  res.w_exp = model.u_exp.row(model.neutral_expression).transpose();
  const Eigen::VectorXd target_markers = pick(target);
  Eigen::VectorXd aligned = target_markers;
  double prev = INFINITY, damping = 1e-3;
  for (int it = 0; it < std::max(1, o.max_iterations); ++it) {
    if (o.rigid) {
      res.target_to_model = umeyama(as_points(target_markers), as_points(sub.evaluate(res.w_id, res.w_exp)), o.with_scale);
      Eigen::Matrix3Xd p = as_points(target_markers);
      for (Eigen::Index c = 0; c < p.cols(); ++c) p.col(c) = res.target_to_model.apply(p.col(c));
      aligned = Eigen::Map<Eigen::VectorXd>(p.data(), p.size());
    }
    if (it == 0) {
      // Eq. 12 with the neutral expression, then Eq. 13 with that identity.
      res.w_id = regularized_solve(sub.with_expression(res.w_exp), aligned, mu_id, sd_id, identity_lambda(o));
      res.w_exp = regularized_solve(sub.with_identity(res.w_id), aligned, mu_exp, sd_exp, expression_lambda(o));
    } else {
      // Plain alternation converges slowly on bilinear models (each step
      // ignores how the other vector would move), so later iterations take
      // a joint damped Gauss-Newton step on both vectors of the same cost.
      joint_step(sub, aligned, mu_id, sd_id, mu_exp, sd_exp, o, res.w_id, res.w_exp, damping);
    }
    const double rms = rms_distance(sub.evaluate(res.w_id, res.w_exp), aligned);
    res.history.push_back(rms);
    res.iterations = it + 1;
    res.marker_rms = rms;
    if (rms == 0 || (it > 0 && prev - rms <= o.tolerance * prev)) break;
    prev = rms;
  }
  return res;
}

}  // namespace furrow

#include "base/geometry/surface_strain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace furrow {

std::optional<InPlaneDeformation> in_plane_deformation(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                                       const Eigen::Vector3d& a1, const Eigen::Vector3d& b1, const Eigen::Vector3d& c1) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, n = e1.cross(e2);
  InPlaneDeformation d;
  d.area = 0.5 * n.norm();
  if (!(d.area > 1e-300)) return std::nullopt;
  d.t1 = e1.normalized(), d.t2 = n.normalized().cross(d.t1);
  Eigen::Matrix2d rest;
  rest << e1.norm(), e2.dot(d.t1), 0, e2.dot(d.t2);
  Eigen::Matrix<double, 3, 2> deformed;
  deformed.col(0) = b1 - a1;
  deformed.col(1) = c1 - a1;
  d.F = deformed * rest.inverse();
  return d;
}

Eigen::VectorXd vertex_strain(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& deformed) {
  if (rest.rows() != deformed.rows())
    throw std::invalid_argument("vertex_strain: the rest pose has " + std::to_string(rest.rows()) + " vertices, the deformed " +
                                std::to_string(deformed.rows()));
  const Eigen::Index n = rest.rows();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n), area = Eigen::VectorXd::Zero(n);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= n)
        throw std::invalid_argument("vertex_strain: triangle " + std::to_string(f) + " names vertex " + std::to_string(F(f, k)) +
                                    " of " + std::to_string(n));
    const auto p = [&](const Eigen::MatrixX3d& m, int k) -> Eigen::Vector3d { return m.row(F(f, k)).transpose(); };
    const auto d = in_plane_deformation(p(rest, 0), p(rest, 1), p(rest, 2), p(deformed, 0), p(deformed, 1), p(deformed, 2));
    if (!d) continue;
    // Its strain: the principal stretch furthest from 1, either way.
    const Eigen::Vector2d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(d->F.transpose() * d->F, Eigen::EigenvaluesOnly).eigenvalues();
    const double strain = std::max(std::abs(std::sqrt(std::max(eig[0], 0.0)) - 1), std::abs(std::sqrt(std::max(eig[1], 0.0)) - 1));
    for (int k = 0; k < 3; ++k) sum[F(f, k)] += d->area * strain, area[F(f, k)] += d->area;
  }
  Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
  for (Eigen::Index v = 0; v < n; ++v)
    if (area[v] > 0) s[v] = sum[v] / area[v];
  return s;
}

}  // namespace furrow

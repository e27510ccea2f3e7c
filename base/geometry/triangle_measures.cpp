#include "base/geometry/triangle_measures.h"

namespace furrow {

Eigen::MatrixX3d triangle_centroids(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V) {
  Eigen::MatrixX3d c(F.rows(), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t) c.row(t) = (V.row(F(t, 0)) + V.row(F(t, 1)) + V.row(F(t, 2))) / 3;
  return c;
}

Eigen::MatrixX3d triangle_normals(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V) {
  Eigen::MatrixX3d n(F.rows(), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    n.row(t) = (b - a).cross(c - a).normalized().transpose();
  }
  return n;
}

double mean_edge_length(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V) {
  double sum = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) sum += (V.row(F(t, k)) - V.row(F(t, (k + 1) % 3))).norm();
  return F.rows() ? sum / double(3 * F.rows()) : 0.0;
}

}  // namespace furrow

#include "base/geometry/vertex_normals.h"

namespace furrow {

Eigen::MatrixX3d vertex_normals(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V) {
  Eigen::MatrixX3d n = Eigen::MatrixX3d::Zero(V.rows(), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::RowVector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    const Eigen::RowVector3d fn = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) n.row(F(t, k)) += fn;
  }
  for (Eigen::Index i = 0; i < n.rows(); ++i) {
    const double l = n.row(i).norm();
    if (l > 0) n.row(i) /= l;
  }
  return n;
}

}  // namespace furrow

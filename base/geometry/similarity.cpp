#include "base/geometry/similarity.h"

#include <stdexcept>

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

}  // namespace furrow

#include "base/geometry/face_size.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace furrow {

double face_size(const Eigen::MatrixX3d& V, const std::vector<int>& vertices) {
  if (vertices.size() < 3) return 0;
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  for (int v : vertices) {
    if (v < 0 || v >= V.rows()) throw std::invalid_argument(fmt::format("face_size: vertex {} is out of range", v));
    centre += V.row(v);
  }
  centre /= double(vertices.size());
  double sq = 0;
  for (int v : vertices) sq += (V.row(v) - centre).squaredNorm();
  return std::sqrt(sq / double(vertices.size()));
}

}  // namespace furrow

#include "nodes/stages/transfer/realtime_wrinkles.h"

#include <fmt/format.h>

#include <stdexcept>

#include "base/geometry/mesh_arrays.h"
#include "base/geometry/vertex_normals.h"
#include "base/geometry/surface_locator.h"
#include "nodes/stages/tensorize/uv_map.h"

namespace furrow {

RealtimeWrinkleTransfer::RealtimeWrinkleTransfer(const TriMesh& reference, const Eigen::MatrixX3d& reference_neutral, int map_size,
                                                 const Eigen::MatrixX3i& target_F, const Eigen::MatrixX3d& target_on_reference,
                                                 double units)
    : map_size_(map_size), target_F_(target_F) {
  if (reference_neutral.rows() != Eigen::Index(reference.n_vertices()))
    throw std::invalid_argument("RealtimeWrinkleTransfer: the reference shape is not of the reference mesh");
  const Eigen::MatrixX3i rF = triangles_of(reference);
  const SurfaceLocator locate(rF, reference_neutral);
  // Target vertex -> the reference vertices around its surface point.
  std::vector<Eigen::Triplet<double>> b;
  for (Eigen::Index i = 0; i < target_on_reference.rows(); ++i) {
    const SurfacePoint s = locate.closest(target_on_reference.row(i).transpose());
    if (!s.found()) throw std::runtime_error(fmt::format("RealtimeWrinkleTransfer: target vertex {} has no reference point", i));
    for (int c = 0; c < 3; ++c) b.emplace_back(i, rF(s.triangle, c), units * s.barycentric[c]);
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> B(target_on_reference.rows(), reference_neutral.rows());
  B.setFromTriplets(b.begin(), b.end());
  texels_to_target_ = B * sampling_operator(reference, map_size, map_size);
}

Eigen::VectorXd RealtimeWrinkleTransfer::wrinkle_of(const std::vector<float>& map) const {
  if (map.size() != size_t(map_size_) * size_t(map_size_))
    throw std::invalid_argument(fmt::format("RealtimeWrinkleTransfer: a {} texel map, {}² expected", map.size(), map_size_));
  return texels_to_target_ * Eigen::Map<const Eigen::VectorXf>(map.data(), Eigen::Index(map.size())).cast<double>();
}

Eigen::MatrixX3d RealtimeWrinkleTransfer::frame(const Eigen::MatrixX3d& target_expression, const std::vector<float>& map, double lambda,
                                                Eigen::VectorXd& wrinkle) const {
  if (target_expression.rows() != texels_to_target_.rows())
    throw std::invalid_argument("RealtimeWrinkleTransfer: the expression is not of the target");
  Eigen::VectorXd w = wrinkle_of(map);
  // Eq. 15 per triangle has the closed form (M_s + λ M_prev) / (1 + λ); on
  // the linearised transfer, the same blend of the wrinkles.
  if (lambda > 0 && wrinkle.size() == w.size()) w = (w + lambda * wrinkle) / (1 + lambda);
  wrinkle = w;
  const Eigen::MatrixX3d n = vertex_normals(target_F_, target_expression);
  return target_expression + n.cwiseProduct(w.replicate(1, 3));
}

}  // namespace furrow

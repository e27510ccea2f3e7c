#include "nodes/transfer/expression_transfer.h"

#include <fmt/format.h>

#include <nanoflann.hpp>

namespace furrow {

namespace {

// DT fixes shapes up to a translation: move the result so its mean
// displacement from the reference neutral is the registration's.
Eigen::MatrixX3d place(const Eigen::MatrixX3d& solved, const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& registered_neutral,
                       const Eigen::MatrixX3d& registered_expression) {
  const Eigen::RowVector3d want = (registered_expression - registered_neutral).colwise().mean();
  const Eigen::RowVector3d have = (solved - rest).colwise().mean();
  return solved.rowwise() + (want - have);
}

Eigen::MatrixX3d centroids(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V) {
  Eigen::MatrixX3d c(F.rows(), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t) c.row(t) = (V.row(F(t, 0)) + V.row(F(t, 1)) + V.row(F(t, 2))) / 3;
  return c;
}

Eigen::Vector3d normal_of(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, Eigen::Index t) {
  const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
  return (b - a).cross(c - a).normalized();
}

}  // namespace

Eigen::MatrixX3d extended_transfer(const DeformationTransfer& reference, const MeshArrays& S, const Eigen::MatrixX3d& Sn,
                                   const Eigen::MatrixX3d& Se) {
  if (Sn.rows() != S.V.rows() || Se.rows() != S.V.rows())
    throw std::invalid_argument(fmt::format("extended transfer: the registered shapes have {} and {} vertices, the reference {}",
                                            Sn.rows(), Se.rows(), S.V.rows()));
  const TriangleTransforms q = deformation_gradients(S.F, Sn, Se);
  Eigen::MatrixX3d pins(Eigen::Index(reference.pinned().size()), 3);
  for (size_t k = 0; k < reference.pinned().size(); ++k) pins.row(Eigen::Index(k)) = S.V.row(reference.pinned()[k]);
  return place(reference.solve(q, pins), S.V, Sn, Se);
}

std::vector<int> triangle_correspondence(const Eigen::MatrixX3i& F_ref, const Eigen::MatrixX3d& Sn, const MeshArrays& T) {
  const Eigen::MatrixX3d target_c = centroids(T.F, T.V), ref_c = centroids(F_ref, Sn);
  using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixX3d, 3, nanoflann::metric_L2_Simple>;
  Tree tree(3, std::cref(target_c), 16);
  tree.index->buildIndex();
  std::vector<int> out(size_t(F_ref.rows()));
  constexpr size_t k = 8;
  for (Eigen::Index t = 0; t < F_ref.rows(); ++t) {
    std::array<Eigen::Index, k> idx;
    std::array<double, k> d2;
    const Eigen::Vector3d p = ref_c.row(t).transpose();
    const size_t found = tree.index->knnSearch(p.data(), k, idx.data(), d2.data());
    const Eigen::Vector3d n = normal_of(F_ref, Sn, t);
    out[size_t(t)] = int(idx[0]);  // nearest, unless a nearby one has a compatible normal
    for (size_t i = 0; i < found; ++i)
      if (normal_of(T.F, T.V, idx[i]).dot(n) > 0) {
        out[size_t(t)] = int(idx[i]);
        break;
      }
  }
  return out;
}

Eigen::MatrixX3d original_transfer(const DeformationTransfer& reference, const MeshArrays& S, const MeshArrays& Tn,
                                   const Eigen::MatrixX3d& Te, const std::vector<int>& correspondence, const Eigen::MatrixX3d& Sn,
                                   const Eigen::MatrixX3d& Se) {
  const TriangleTransforms q = deformation_gradients(Tn.F, Tn.V, Te);
  Eigen::MatrixX3d pins(Eigen::Index(reference.pinned().size()), 3);
  for (size_t k = 0; k < reference.pinned().size(); ++k) pins.row(Eigen::Index(k)) = S.V.row(reference.pinned()[k]);
  return place(reference.solve(q, pins, correspondence), S.V, Sn, Se);
}

}  // namespace furrow

#pragma once
// The per-frame wrinkle transfer reduced to what a frame must compute once
// a target is set up, for real time: a decoded reference wrinkle map goes
// onto the target's expression through one sparse operator made in advance
// (the map read at the reference's vertices, as sample_map reads it, then
// carried to the target's vertices at the reference surface points they
// registered to), Eq. 15's temporal term as its per-triangle closed form
// (M = (M_s + λ M_prev) / (1 + λ), here on the wrinkle along the normals),
// and the displacement along the target's normals. It is the full path's
// Eq. 14/15 (wrinkle_transfer.h) linearised about the registration: no
// solve per frame; how far from it, `make bench` measures.
//
//   RealtimeWrinkleTransfer rt(reference.neutral, ref_neutral, 128, target_F, wt.on_reference(ref_neutral));
//   Eigen::VectorXd wrinkle;                           // empty: the first frame (Eq. 14)
//   for each frame: X = rt.frame(target_e, map, 0.2, wrinkle);
//
// Plain Eigen/OpenMesh; no engine dependency.
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <vector>

#include "base/geometry/tri_mesh.h"

namespace furrow {

class RealtimeWrinkleTransfer {
 public:
  // `reference`: the maps' topology with UVs; `reference_neutral` its rest
  // shape (V × 3); `target_on_reference`: the target's neutral vertices
  // placed on that shape (WrinkleTransfer::on_reference); `units`: target
  // units per reference unit (the wrinkle scales with the face).
  RealtimeWrinkleTransfer(const TriMesh& reference, const Eigen::MatrixX3d& reference_neutral, int map_size,
                          const Eigen::MatrixX3i& target_F, const Eigen::MatrixX3d& target_on_reference, double units = 1);

  // T'_{e+w} of one frame: `map` (map_size², reference units along its
  // normals) onto `target_expression` (T'_e). `wrinkle` holds the previous
  // frame's wrinkle per target vertex (empty for the first: Eq. 14) and
  // receives this frame's.
  Eigen::MatrixX3d frame(const Eigen::MatrixX3d& target_expression, const std::vector<float>& map, double lambda,
                         Eigen::VectorXd& wrinkle) const;

  // The wrinkle alone (before the temporal term): the operator on the map.
  Eigen::VectorXd wrinkle_of(const std::vector<float>& map) const;
  const Eigen::SparseMatrix<double, Eigen::RowMajor>& texels_to_target() const { return texels_to_target_; }

 private:
  int map_size_;
  Eigen::MatrixX3i target_F_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> texels_to_target_;  // target vertices × map texels
};

}  // namespace furrow

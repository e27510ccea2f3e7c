#pragma once
// How much a surface deforms in its own plane between two poses of one
// topology, per vertex: each triangle's principal stretches λ1 ≤ λ2 (the
// singular values of its in-plane deformation gradient, rest → deformed),
// its strain max(|λ1 − 1|, |λ2 − 1|) (0: moved rigidly or not at all, 0.05:
// stretched or compressed by 5% along some direction), averaged over a
// vertex's triangles by their rest areas. Rigid motion and uniform
// translation give 0 exactly (up to rounding); bending without stretching
// gives 0 too, as skin that folds without compressing wrinkles no more.
//
//   Eigen::VectorXd s = vertex_strain(F, rest_positions, deformed_positions);
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <optional>

namespace furrow {

// A triangle's in-plane deformation gradient from rest (a, b, c) to
// deformed (a1, b1, c1): F (3 × 2) maps the rest triangle's own frame
// (t1 along its first edge, t2 in its plane) to the deformed edges; FᵀF's
// eigenvalues are the squared principal stretches. Empty for a rest
// triangle of (almost) no area.
struct InPlaneDeformation {
  Eigen::Matrix<double, 3, 2> F;
  Eigen::Vector3d t1, t2;
  double area = 0;  // the rest triangle's
};
std::optional<InPlaneDeformation> in_plane_deformation(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                                       const Eigen::Vector3d& a1, const Eigen::Vector3d& b1, const Eigen::Vector3d& c1);

// Throws std::invalid_argument when the two poses differ in size or a
// triangle names a vertex they lack. Vertices in no triangle (or only in
// triangles of zero rest area) get 0.
Eigen::VectorXd vertex_strain(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& deformed);

}  // namespace furrow

#pragma once
// Giving the reference face a target's expression (the paper's section 6.1,
// Fig. 5), two ways:
//
// - extended (the paper's Eq. 11): register the reference neutral S_n onto
//   the target's neutral T_n and expression T_e (S̃_n, S̃_e: the reference's
//   topology, the target's shapes), take the per-triangle transforms
//   S̃_n → S̃_e and apply them one to one to S_n's own triangles;
// - original (Sumner & Popović): transforms T_n → T_e on the target's
//   triangles, given to each reference triangle through a triangle
//   correspondence (the target triangle nearest to it once S_n is
//   registered onto T_n, with compatible normals).
//
// Both solve on the reference's rest mesh with one factorization (build a
// DeformationTransfer for S_n once and pass it to every expression).
// Translation, free in deformation transfer, is set so the mean
// displacement equals the registration's. Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <utility>
#include <vector>

#include "nodes/registration/nonrigid_icp.h"
#include "nodes/transfer/deformation_transfer.h"

namespace furrow {

struct MeshArrays {
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d V;
};

// The reference's neutral registered onto a target shape (S̃), with its report.
struct RegisteredShape {
  Eigen::MatrixX3d positions;
  RegistrationReport report;
};

// S_e by the extended scheme from S̃_n and S̃_e (the reference's topology).
Eigen::MatrixX3d extended_transfer(const DeformationTransfer& reference, const MeshArrays& reference_neutral,
                                   const Eigen::MatrixX3d& registered_neutral, const Eigen::MatrixX3d& registered_expression);

// Sumner's triangle correspondence: for every reference triangle, the target
// triangle whose centroid is nearest to the registered reference triangle's
// among those whose normal is within 90° of it.
std::vector<int> triangle_correspondence(const Eigen::MatrixX3i& reference_F, const Eigen::MatrixX3d& registered_neutral,
                                         const MeshArrays& target_neutral);

// S_e by the original scheme: T_n → T_e transforms through `correspondence`.
Eigen::MatrixX3d original_transfer(const DeformationTransfer& reference, const MeshArrays& reference_neutral,
                                   const MeshArrays& target_neutral, const Eigen::MatrixX3d& target_expression,
                                   const std::vector<int>& correspondence, const Eigen::MatrixX3d& registered_neutral,
                                   const Eigen::MatrixX3d& registered_expression);

}  // namespace furrow

#pragma once
// The rest of a face's 68 landmarks from a few given ones: the reference,
// which has all 68, is registered onto the face with the given pairs as
// markers (non-rigid ICP), and each missing landmark is the face's vertex
// nearest to where the reference's landmark landed. The distance between
// the two is the landmark's residual: large where the reference's point
// floats past the face (a landmark the face may not have).
//
//   LandmarkCompletion c = complete_landmarks(ref_F, ref_V, ref_landmarks, F, V, given);
//   c.landmarks[k];   // given[k] where given, else found
//   c.residual[k];    // target units; 0 where given
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <vector>

#include "nodes/registration/nonrigid_icp.h"

namespace furrow {

struct LandmarkCompletion {
  std::vector<int> landmarks;     // the face's vertex per landmark (-1 where the reference has none either)
  std::vector<double> residual;   // distance from the registered reference landmark to that vertex; 0 where given
  std::vector<bool> found;        // chosen here (not given)
  RegistrationReport registration;
};

// `reference_landmarks` and `given` are in the same order (iBUG 68), -1
// where missing. Throws std::invalid_argument when the lists differ in
// length or fewer than 5 pairs are given on both faces.
LandmarkCompletion complete_landmarks(const Eigen::MatrixX3i& reference_F, const Eigen::MatrixX3d& reference_V,
                                      const std::vector<int>& reference_landmarks, const Eigen::MatrixX3i& F,
                                      const Eigen::MatrixX3d& V, const std::vector<int>& given,
                                      const NonRigidIcpOptions& options = {});

}  // namespace furrow

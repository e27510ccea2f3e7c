#pragma once
// Sumner & Popović's triangle correspondence (Deformation Transfer for
// Triangle Meshes, SIGGRAPH 2004, section 5): what the paper's Fig. 5
// compares its extended scheme against.
//
// 1. The source mesh is deformed towards the target, with the markers as
//    hard constraints (each source marker vertex placed on its target
//    vertex), minimising over the deformed vertices (and one fourth vertex
//    per triangle)
//      w_S·Σ_adjacent ‖T_i − T_j‖² + w_I·Σ_i ‖T_i − I‖² + w_C·Σ_v ‖v − c_v‖²
//    (T_i the triangle's transform from the source's rest shape, c_v the
//    closest valid point: the nearest target point whose triangle normal is
//    within 90° of v's). First with w_C = 0, then with w_C rising step by
//    step, the closest points found again each time.
// 2. Two triangles are compatible when their centroids are within a
//    threshold and their normals within 90°. Every source triangle is
//    paired with its closest compatible target triangle, and every target
//    triangle with its closest compatible source triangle: many-to-many,
//    from both sides; a triangle with no compatible partner in range stays
//    unpaired.
//
// Units: the source is first brought to the target by the markers'
// similarity and everything divided by the target's size, so the weights
// mean the same in cm, mm or metres (Sumner's meshes were of unit size).
//
//   auto pairs = sumner_correspondence(F_src, V_src, F_tgt, V_tgt, markers);
//   // pairs: (source triangle, target triangle)
//
// Plain Eigen (nanoflann for the searches); no engine dependency.
#include <Eigen/Dense>
#include <utility>
#include <vector>

namespace furrow {

struct SumnerCorrespondenceOptions {
  double smoothness_weight = 1.0;   // w_S
  double identity_weight = 0.001;   // w_I
  // w_C per step after the first (w_C = 0): Sumner's 1 to 5000 in four steps.
  std::vector<double> closest_weights = {1.0, 17.1, 292.4, 5000.0};
  // Compatible centroids are at most this far apart, in mean edge lengths of
  // the coarser mesh (Sumner leaves the threshold to the user; this keeps
  // it meaningful for any pair of resolutions).
  double threshold_edges = 2.0;
};

struct SumnerCorrespondence {
  Eigen::MatrixX3d deformed_source;  // step 1's result (target units)
  std::vector<std::pair<int, int>> pairs;  // (source triangle, target triangle), no duplicates
  int unpaired_source = 0, unpaired_target = 0;
};

// `markers`: (source vertex, target vertex) pairs, at least 4. Throws
// std::invalid_argument for markers out of range or too few.
SumnerCorrespondence sumner_correspondence(const Eigen::MatrixX3i& source_F, const Eigen::MatrixX3d& source_V,
                                           const Eigen::MatrixX3i& target_F, const Eigen::MatrixX3d& target_V,
                                           const std::vector<std::pair<int, int>>& markers,
                                           const SumnerCorrespondenceOptions& options = {});

}  // namespace furrow

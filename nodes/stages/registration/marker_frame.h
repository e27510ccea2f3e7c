#pragma once
// A common frame for two meshes tied by markers, for solvers whose weights
// must not depend on units or pose (NICP, Sumner's correspondence): the
// source moved by the markers' similarity (Umeyama) onto the target, then
// both centred on the target and divided by its RMS radius. Checks the
// markers (at least 4, indices in range), naming `who` in its errors.
// Plain Eigen.
#include <Eigen/Dense>
#include <utility>
#include <vector>

namespace furrow {

struct MarkerFrame {
  Eigen::MatrixX3d source, target;  // both in the common frame
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  double size = 1;                  // the target's RMS radius
  double scale = 1;                 // the similarity's (target units per source unit)
  // How far the markers stay apart after the similarity, RMS, over the
  // target markers' own RMS spread: 0 for the same points of one shape,
  // about 0.05-0.1 for two people, near 1 for markers on other points.
  double marker_misfit = 0;
  int worst_marker = 0;             // the marker farthest off after the similarity
  // Positions in the common frame back in the target's units.
  Eigen::MatrixX3d to_target_units(const Eigen::MatrixX3d& p) const { return (p * size).rowwise() + centre; }
};

// `markers`: (source vertex, target vertex). Throws std::invalid_argument.
MarkerFrame marker_frame(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target,
                         const std::vector<std::pair<int, int>>& markers, const char* who);

}  // namespace furrow

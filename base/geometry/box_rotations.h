#pragma once
// The 24 rotations that map the coordinate axes onto signed coordinate
// axes: every way of laying one box's axes onto another's (the markerless
// search's starts), and the one nearest a given rotation (a face's frame
// snapped to the mesh's axes).
//
//   for (const Eigen::Matrix3d& G : box_rotations()) ...;
//   Eigen::Matrix3d axes = nearest_box_rotation(R);  // R tilted 10 degrees: the upright one
//
// Plain Eigen.
#include <Eigen/Dense>
#include <vector>

namespace furrow {

const std::vector<Eigen::Matrix3d>& box_rotations();
// The box rotation G with the largest trace(Gᵀ R): nearest to R.
Eigen::Matrix3d nearest_box_rotation(const Eigen::Matrix3d& R);

}  // namespace furrow

#pragma once
// Per-triangle centroids and unit normals, and the mean edge length, of a
// triangle mesh as plain arrays (for the correspondence searches and the
// unit-free tolerances of registration and Sumner's correspondence). A
// degenerate triangle gets a zero normal.
#include <Eigen/Dense>

namespace furrow {

Eigen::MatrixX3d triangle_centroids(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V);
Eigen::MatrixX3d triangle_normals(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V);
double mean_edge_length(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V);

}  // namespace furrow

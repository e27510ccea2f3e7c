#pragma once
// Area-weighted unit vertex normals of a triangle mesh (each triangle adds
// its unnormalised cross product to its corners), plain Eigen in and out,
// for code that has arrays rather than an OpenMesh mesh. A vertex in no
// triangle, or only in degenerate ones, gets a zero normal.
//
//   Eigen::MatrixX3d n = vertex_normals(F, V);
#include <Eigen/Dense>

namespace furrow {

Eigen::MatrixX3d vertex_normals(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V);

}  // namespace furrow

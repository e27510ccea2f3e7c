#pragma once
// A TriMesh as plain arrays for the Eigen-only geometry libraries, and back:
// triangles (F × 3 vertex indices), positions (V × 3), per-corner UVs
// (F × 6, u0 v0 u1 v1 u2 v2, in F's corner order; empty without UVs).
//
//   Eigen::MatrixX3i F = triangles_of(mesh);
//   Eigen::MatrixX3d V = positions_of(mesh);
//   TriMesh back = mesh_from_arrays(F, V, corner_uvs_of(mesh));
#include <Eigen/Dense>

#include "base/geometry/tri_mesh.h"

namespace furrow {

Eigen::MatrixX3i triangles_of(const TriMesh& mesh);
Eigen::MatrixX3d positions_of(const TriMesh& mesh);
Eigen::MatrixXd corner_uvs_of(const TriMesh& mesh);

// Positions cross every library boundary as V × 3 rows. Stacked xyz
// (3·V: x0 y0 z0 x1 ...) is the layout of a linear model's columns only
// (face-model modes, the bilinear data tensor and core, where a face is one
// column); these two convert between the layouts, exactly.
Eigen::MatrixX3d rows_of(const Eigen::VectorXd& stacked);
Eigen::VectorXd stacked_of(const Eigen::MatrixX3d& rows);

// A mesh from arrays; throws std::runtime_error naming a triangle OpenMesh
// refuses (non-manifold). `corner_uv` may be empty.
TriMesh mesh_from_arrays(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const Eigen::MatrixXd& corner_uv = {});

}  // namespace furrow

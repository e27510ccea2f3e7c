#pragma once
// Plain arrays of a face model's meshes for the geometry tests: triangles
// of an OpenMesh TriMesh, and stacked xyz positions as rows.
#include <Eigen/Dense>

#include "graph/types/tri_mesh.h"
#include "nodes/mesh_io/mesh_arrays.h"

namespace furrow::testing {

// The project's own conversion (nodes/mesh_io/mesh_arrays.h).
inline Eigen::MatrixX3i faces_of(const TriMesh& m) { return triangles_of(m); }

inline Eigen::MatrixX3d rows_of(const Eigen::VectorXd& stacked) {
  Eigen::MatrixX3d V(stacked.size() / 3, 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) = stacked.segment<3>(3 * i).transpose();
  return V;
}

}  // namespace furrow::testing

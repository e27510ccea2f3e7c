#pragma once
// Plain arrays of a face model's meshes for the geometry tests: triangles
// of an OpenMesh TriMesh.
#include <Eigen/Dense>

#include "base/geometry/tri_mesh.h"
#include "base/geometry/mesh_arrays.h"

namespace furrow::testing {

// The project's own conversion (base/geometry/mesh_arrays.h).
inline Eigen::MatrixX3i faces_of(const TriMesh& m) { return triangles_of(m); }

}  // namespace furrow::testing

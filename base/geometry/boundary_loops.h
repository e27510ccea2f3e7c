#pragma once
// A mesh's boundary loops (its rim, and holes such as eyes and a mouth),
// each as its vertices in the direction of its boundary halfedges.
//
//   for (const auto& loop : boundary_loops(mesh)) ...;  // loop[i] -> loop[i + 1] runs along the boundary
#include <vector>

#include "base/geometry/tri_mesh.h"

namespace furrow {

std::vector<std::vector<TriMesh::VertexHandle>> boundary_loops(const TriMesh& mesh);

}  // namespace furrow

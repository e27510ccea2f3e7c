#pragma once
// Consistent, outward winding for a triangle soup, before it becomes a
// half-edge mesh (OpenMesh refuses a triangle whose winding disagrees with a
// neighbour's, so a half-reversed file would lose half its faces).
//
// Per edge-connected component (triangles sharing an edge with exactly one
// other), the first triangle's winding is spread breadth-first so that every
// shared edge is walked in opposite directions; then the component is turned
// outward: the area-weighted normals must point away from the component's
// centroid on balance (true of a closed head and of an open face shell,
// whose centroid lies behind the skin).
//
//   std::vector<std::array<int, 3>> tris = ...;
//   OrientationReport r = orient_triangles(tris, positions);   // tris rewound in place
//   if (r.non_orientable_components) ...                       // a Möbius-like fold
#include <array>
#include <cstddef>
#include <vector>

#include "base/geometry/tri_mesh.h"

namespace furrow {

struct OrientationReport {
  size_t components = 0;                 // edge-connected components
  size_t reversed = 0;                   // triangles whose winding changed
  size_t components_turned_outward = 0;  // components flipped as a whole
  size_t non_orientable_components = 0;  // no consistent winding exists (left as found after the spread)
};

// Rewinds `triangles` (vertex indices into `positions`) in place.
OrientationReport orient_triangles(std::vector<std::array<int, 3>>& triangles, const std::vector<TriMesh::Point>& positions);

}  // namespace furrow

#pragma once
// A face mesh closed into a head: its outer rim swept back over an
// ellipsoid around the skull, ring by ring, to a pole at the back of the
// head, so the result is one connected surface with scalp, temples, the
// back of the head and the underside of the jaw: the shape of a scanned
// head, for testing what a whole head does to a pipeline built for faces.
// The face's vertices keep their indices (its landmarks stay valid); the
// inner holes (eyes, mouth) stay open; the new triangles continue the
// face's winding. Plain OpenMesh/Eigen; no engine dependency.
//
//   TriMesh head = close_into_head(make_procedural_face({60}).neutral);
#include "base/geometry/tri_mesh.h"

namespace furrow {

// `rings`: rings of new vertices between the rim and the pole. Throws
// std::invalid_argument for a mesh without a boundary.
TriMesh close_into_head(const TriMesh& face, int rings = 12);

}  // namespace furrow

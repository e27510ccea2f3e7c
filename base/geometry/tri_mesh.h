#pragma once
// The triangle-mesh kernel every geometry stage uses: OpenMesh, double
// precision, per-corner (halfedge) UVs so UV seams survive. Plain OpenMesh,
// no engine dependency, so algorithms can include it alone. It stores no
// normals: base/geometry/vertex_normals.h computes them from the positions, so they
// are never stale and every stage uses the same ones.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace furrow {

struct MeshTraits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
  typedef OpenMesh::Vec2d TexCoord2D;
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

}  // namespace furrow

#pragma once
// Small meshes with known answers, shared by the tests.
#include <memory>

#include "nodes/values/mesh.h"

namespace furrow::test {

// Two triangles sharing edge a-c; every corner has its own UV, so a and c
// carry two UVs each (a seam). Optionally with a scalar and a vector property.
inline std::shared_ptr<Mesh> two_triangles_with_seam(bool with_properties = true) {
  auto m = std::make_shared<Mesh>();
  auto& t = m->mesh;
  auto a = t.add_vertex({0, 0, 0}), b = t.add_vertex({1, 0, 0}), c = t.add_vertex({1, 1, 0}), d = t.add_vertex({0, 1, 0.5});
  t.add_face(a, b, c);
  t.add_face(a, c, d);
  t.request_halfedge_texcoords2D();
  double u = 0;
  for (auto f : t.faces())
    for (auto h : t.fh_range(f)) {
      u += 0.1;
      t.set_texcoord2D(h, TriMesh::TexCoord2D(u, 1 - u));
    }
  if (with_properties) {
    auto disp = m->add_scalar_property("displacement");
    for (auto v : t.vertices()) t.property(disp, v) = 0.01 * v.idx();
    auto off = m->add_vector_property("offset");
    for (auto v : t.vertices()) t.property(off, v) = OpenMesh::Vec3d(v.idx(), -v.idx(), 2.0);
  }
  return m;
}

}  // namespace furrow::test

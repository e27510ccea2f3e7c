#include "base/geometry/boundary_loops.h"

namespace furrow {

std::vector<std::vector<TriMesh::VertexHandle>> boundary_loops(const TriMesh& m) {
  std::vector<std::vector<TriMesh::VertexHandle>> loops;
  std::vector<char> seen(m.n_halfedges(), 0);
  for (auto h : m.halfedges()) {
    if (!m.is_boundary(h) || seen[size_t(h.idx())]) continue;
    std::vector<TriMesh::VertexHandle> loop;
    for (auto g = h; !seen[size_t(g.idx())]; g = m.next_halfedge_handle(g)) {
      seen[size_t(g.idx())] = 1;
      loop.push_back(m.from_vertex_handle(g));
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace furrow

#include "base/geometry/mesh_arrays.h"

#include <fmt/format.h>

#include <stdexcept>

namespace furrow {

Eigen::MatrixX3i triangles_of(const TriMesh& m) {
  Eigen::MatrixX3i F(Eigen::Index(m.n_faces()), 3);
  for (auto f : m.faces()) {
    int k = 0;
    for (auto v : m.fv_range(f)) F(f.idx(), k++) = v.idx();
  }
  return F;
}

Eigen::MatrixX3d positions_of(const TriMesh& m) {
  Eigen::MatrixX3d P(Eigen::Index(m.n_vertices()), 3);
  for (auto v : m.vertices())
    for (int c = 0; c < 3; ++c) P(v.idx(), c) = m.point(v)[c];
  return P;
}

Eigen::MatrixX3d rows_of(const Eigen::VectorXd& stacked) {
  if (stacked.size() % 3) throw std::invalid_argument(fmt::format("stacked positions: {} values is not a multiple of 3", stacked.size()));
  Eigen::MatrixX3d V(stacked.size() / 3, 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) V.row(i) = stacked.segment<3>(3 * i).transpose();
  return V;
}

Eigen::VectorXd stacked_of(const Eigen::MatrixX3d& V) {
  Eigen::VectorXd stacked(3 * V.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) stacked.segment<3>(3 * i) = V.row(i).transpose();
  return stacked;
}

Eigen::MatrixXd corner_uvs_of(const TriMesh& m) {
  if (!m.has_halfedge_texcoords2D()) return {};
  Eigen::MatrixXd uv(Eigen::Index(m.n_faces()), 6);
  for (auto f : m.faces()) {
    int c = 0;  // corners matched by vertex: fh_range and fv_range need not start at the same corner
    for (auto v : m.fv_range(f)) {
      for (auto h : m.fh_range(f))
        if (m.to_vertex_handle(h) == v) uv(f.idx(), 2 * c) = m.texcoord2D(h)[0], uv(f.idx(), 2 * c + 1) = m.texcoord2D(h)[1];
      ++c;
    }
  }
  return uv;
}

TriMesh mesh_from_arrays(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const Eigen::MatrixXd& corner_uv) {
  TriMesh m;
  for (Eigen::Index v = 0; v < V.rows(); ++v) m.add_vertex(TriMesh::Point(V(v, 0), V(v, 1), V(v, 2)));
  const bool uv = corner_uv.size() > 0;
  if (uv) m.request_halfedge_texcoords2D();
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const auto f = m.add_face(TriMesh::VertexHandle(F(t, 0)), TriMesh::VertexHandle(F(t, 1)), TriMesh::VertexHandle(F(t, 2)));
    if (!f.is_valid()) throw std::runtime_error(fmt::format("triangle {} could not be added (it makes the mesh non-manifold)", t));
    if (!uv) continue;
    for (auto h : m.fh_range(f))
      for (int k = 0; k < 3; ++k)
        if (m.to_vertex_handle(h).idx() == F(t, k)) m.set_texcoord2D(h, TriMesh::TexCoord2D(corner_uv(t, 2 * k), corner_uv(t, 2 * k + 1)));
  }
  return m;
}

}  // namespace furrow

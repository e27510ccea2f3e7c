#include "nodes/mesh_io/polygon_soup.h"

#include <algorithm>

namespace furrow {

TriMesh build_tri_mesh(const PolygonSoup& soup, const MeshReadOptions& opts, const std::string& file,
                       const std::function<std::string(size_t)>& where, MeshReadReport* report) {
  const auto& positions = soup.positions;
  if (opts.keep_vertices > positions.size())
    throw MeshReadError(file + ": asked to keep " + std::to_string(opts.keep_vertices) + " vertices, the file has " +
                        std::to_string(positions.size()));
  const size_t keep = opts.keep_vertices ? opts.keep_vertices : positions.size();
  MeshReadReport rep;
  TriMesh mesh;
  for (size_t i = 0; i < keep; ++i) mesh.add_vertex(positions[i]);
  const bool has_uv = std::any_of(soup.polygons.begin(), soup.polygons.end(),
                                  [](const auto& p) { return !p.empty() && p[0].t >= 0; });
  if (has_uv) mesh.request_halfedge_texcoords2D();
  for (size_t p = 0; p < soup.polygons.size(); ++p) {
    const auto& poly = soup.polygons[p];
    rep.polygons++;
    if (std::any_of(poly.begin(), poly.end(), [&](const PolygonCorner& c) { return size_t(c.v) >= keep; })) {
      rep.dropped_outside++;
      continue;
    }
    for (size_t k = 1; k + 1 < poly.size(); ++k) {  // fan triangulation
      const PolygonCorner tri[3] = {poly[0], poly[k], poly[k + 1]};
      if (tri[0].v == tri[1].v || tri[1].v == tri[2].v || tri[0].v == tri[2].v) { rep.dropped_degenerate++; continue; }
      const auto e1 = positions[size_t(tri[1].v)] - positions[size_t(tri[0].v)];
      const auto e2 = positions[size_t(tri[2].v)] - positions[size_t(tri[0].v)];
      if (OpenMesh::cross(e1, e2).norm() == 0.0) { rep.dropped_degenerate++; continue; }
      const auto f = mesh.add_face(TriMesh::VertexHandle(int(tri[0].v)), TriMesh::VertexHandle(int(tri[1].v)),
                                   TriMesh::VertexHandle(int(tri[2].v)));
      if (!f.is_valid()) {
        if (opts.strict_manifold) throw MeshReadError(where(soup.polygon_lines[p]) + ": this face makes the mesh non-manifold");
        rep.dropped_non_manifold++;
        continue;
      }
      rep.triangles++;
      if (has_uv)
        for (auto h : mesh.fh_range(f)) {
          const int vi = mesh.to_vertex_handle(h).idx();
          for (const auto& c : tri)
            if (c.v == vi) mesh.set_texcoord2D(h, soup.uvs[size_t(c.t)]);
        }
    }
  }
  if (mesh.n_faces() == 0) throw MeshReadError(file + ": no usable faces");
  rep.vertices = mesh.n_vertices();
  rep.uvs = soup.uvs.size();
  rep.has_uvs = has_uv;
  if (report) *report = rep;
  return mesh;
}

}  // namespace furrow

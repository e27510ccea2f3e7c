#include "nodes/stages/mesh_io/polygon_soup.h"

#include <algorithm>
#include <array>

#include "base/geometry/boundary_loops.h"
#include "base/geometry/orient_triangles.h"

namespace furrow {

namespace {

struct SoupTriangle {
  std::array<PolygonCorner, 3> corners;
  size_t polygon;
};

// Phase 1: fan triangulation; degenerate and cut-off triangles counted away.
std::vector<SoupTriangle> triangulate(const PolygonSoup& soup, size_t keep, MeshReadReport& rep) {
  const auto& positions = soup.positions;
  std::vector<SoupTriangle> out;
  for (size_t p = 0; p < soup.polygons.size(); ++p) {
    const auto& poly = soup.polygons[p];
    rep.polygons++;
    if (std::any_of(poly.begin(), poly.end(), [&](const PolygonCorner& c) { return size_t(c.v) >= keep; })) {
      rep.dropped_outside++;
      continue;
    }
    for (size_t k = 1; k + 1 < poly.size(); ++k) {
      const std::array<PolygonCorner, 3> tri = {poly[0], poly[k], poly[k + 1]};
      if (tri[0].v == tri[1].v || tri[1].v == tri[2].v || tri[0].v == tri[2].v) { rep.dropped_degenerate++; continue; }
      const auto e1 = positions[size_t(tri[1].v)] - positions[size_t(tri[0].v)];
      const auto e2 = positions[size_t(tri[2].v)] - positions[size_t(tri[0].v)];
      if (OpenMesh::cross(e1, e2).norm() == 0.0) { rep.dropped_degenerate++; continue; }
      out.push_back({tri, p});
    }
  }
  return out;
}

// Phase 2 (optional): consistent, outward winding; a reversed triangle's
// corners swap, each keeping its UV.
void orient(std::vector<SoupTriangle>& tris, const PolygonSoup& soup, MeshReadReport& rep) {
  std::vector<std::array<int, 3>> idx(tris.size());
  for (size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) idx[t][size_t(k)] = int(tris[t].corners[size_t(k)].v);
  const OrientationReport o = orient_triangles(idx, soup.positions);
  for (size_t t = 0; t < tris.size(); ++t)
    if (idx[t][1] != tris[t].corners[1].v) std::swap(tris[t].corners[1], tris[t].corners[2]);
  rep.reoriented = o.reversed, rep.components = o.components, rep.non_orientable = o.non_orientable_components;
}

// Phase 3: the half-edge mesh on vertices `vertex_of_file` maps to (-1:
// not in the mesh); triangles OpenMesh refuses are dropped (or an error);
// `kept` receives the triangles that went in.
TriMesh assemble(const std::vector<SoupTriangle>& tris, const PolygonSoup& soup, const std::vector<int>& vertex_of_file,
                 size_t n_vertices, bool has_uv, const MeshReadOptions& opts,
                 const std::function<std::string(size_t)>& where, MeshReadReport& rep, std::vector<SoupTriangle>& kept) {
  TriMesh mesh;
  std::vector<size_t> file_of(n_vertices);
  for (size_t i = 0; i < vertex_of_file.size(); ++i)
    if (vertex_of_file[i] >= 0) file_of[size_t(vertex_of_file[i])] = i;
  for (size_t v = 0; v < n_vertices; ++v) mesh.add_vertex(soup.positions[file_of[v]]);
  if (has_uv) mesh.request_halfedge_texcoords2D();
  for (const SoupTriangle& t : tris) {
    const auto f = mesh.add_face(TriMesh::VertexHandle(vertex_of_file[size_t(t.corners[0].v)]),
                                 TriMesh::VertexHandle(vertex_of_file[size_t(t.corners[1].v)]),
                                 TriMesh::VertexHandle(vertex_of_file[size_t(t.corners[2].v)]));
    if (!f.is_valid()) {
      if (opts.strict_manifold) throw MeshReadError(where(soup.polygon_lines[t.polygon]) + ": this face makes the mesh non-manifold");
      rep.dropped_non_manifold++;
      continue;
    }
    rep.triangles++;
    kept.push_back(t);
    if (has_uv)
      for (auto h : mesh.fh_range(f)) {
        const int vi = mesh.to_vertex_handle(h).idx();
        for (const auto& c : t.corners)
          if (vertex_of_file[size_t(c.v)] == vi) mesh.set_texcoord2D(h, soup.uvs[size_t(c.t)]);
      }
  }
  return mesh;
}

}  // namespace

TriMesh build_tri_mesh(const PolygonSoup& soup, const MeshReadOptions& opts, const std::string& file,
                       const std::function<std::string(size_t)>& where, MeshReadReport* report) {
  const auto& positions = soup.positions;
  if (opts.keep_vertices > positions.size())
    throw MeshReadError(file + ": asked to keep " + std::to_string(opts.keep_vertices) + " vertices, the file has " +
                        std::to_string(positions.size()));
  const size_t keep = opts.keep_vertices ? opts.keep_vertices : positions.size();
  MeshReadReport rep;
  const bool has_uv = std::any_of(soup.polygons.begin(), soup.polygons.end(),
                                  [](const auto& p) { return !p.empty() && p[0].t >= 0; });
  std::vector<SoupTriangle> tris = triangulate(soup, keep, rep);
  if (opts.orient) orient(tris, soup, rep);
  std::vector<int> identity(keep);
  for (size_t i = 0; i < keep; ++i) identity[i] = int(i);
  std::vector<SoupTriangle> kept;
  TriMesh mesh = assemble(tris, soup, identity, keep, has_uv, opts, where, rep, kept);
  if (opts.drop_unreferenced) {
    // Again on the vertices the kept triangles use, in file order: the same
    // triangles go in, so nothing else changes.
    std::vector<int> compact(keep, -1);
    for (const auto& t : kept)
      for (const auto& c : t.corners) compact[size_t(c.v)] = 0;
    size_t n = 0;
    for (size_t i = 0; i < keep; ++i)
      if (compact[i] == 0) compact[i] = int(n++), rep.source_vertex.push_back(i);
    rep.dropped_unreferenced = keep - n;
    if (rep.dropped_unreferenced) {
      MeshReadReport again;  // counts stay the first assembly's
      std::vector<SoupTriangle> same;
      mesh = assemble(kept, soup, compact, n, has_uv, opts, where, again, same);
    }
    else rep.source_vertex.clear();
  }
  if (mesh.n_faces() == 0) throw MeshReadError(file + ": no usable faces");
  rep.vertices = mesh.n_vertices();
  rep.uvs = soup.uvs.size();
  rep.has_uvs = has_uv;
  rep.boundary_loops = boundary_loops(mesh).size();
  if (report) *report = rep;
  return mesh;
}

}  // namespace furrow

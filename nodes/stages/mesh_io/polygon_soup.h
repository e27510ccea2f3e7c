#pragma once
// What every mesh reader produces before it becomes a TriMesh: positions,
// texture coordinates indexed independently of positions (so UV seams and
// permuted layouts survive), and polygons of (position, uv) corners with the
// place in the file they came from. build_tri_mesh() turns that into the
// triangle mesh the stages use, with the same checks for every format.
#include <cstddef>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/geometry/tri_mesh.h"

namespace furrow {

struct MeshReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MeshReadOptions {
  // Keep only the first N vertices (0: all); polygons that use others are
  // dropped. ICT-FaceKit's face region is its first 9,409 vertices.
  size_t keep_vertices = 0;
  // Non-manifold polygons are an error (naming where) rather than dropped.
  bool strict_manifold = false;
  // Hygiene for meshes from elsewhere (scans, other tools): make the winding
  // consistent and outward before OpenMesh sees it (orient_triangles.h),
  // and drop vertices no kept triangle uses (report.source_vertex maps the
  // kept ones back to the file's indices, for landmark lists).
  bool orient = false;
  bool drop_unreferenced = false;
};

struct MeshReadReport {
  size_t vertices = 0, uvs = 0, polygons = 0, triangles = 0;
  size_t dropped_degenerate = 0, dropped_non_manifold = 0, dropped_outside = 0;
  size_t dropped_unreferenced = 0;
  size_t reoriented = 0;              // triangles whose winding `orient` changed
  size_t components = 0;              // edge-connected pieces (with `orient`)
  size_t non_orientable = 0;          // pieces no winding makes consistent
  size_t boundary_loops = 0;          // holes and open rims (a face mask has its rim, eyes and mouth)
  std::vector<size_t> source_vertex;  // file index of each vertex; empty: the identity
  bool has_uvs = false;
  std::vector<std::string> warnings;  // what a format's reader left out (glTF: skins, node motion)
};

// Named per-vertex scalars a file carries beside positions (PLY properties
// such as "displacement"), one value per vertex.
using VertexScalars = std::map<std::string, std::vector<double>>;

struct PolygonCorner {
  long v = -1;  // 0-based position index
  long t = -1;  // 0-based uv index; -1 when the polygon has no UVs
};

struct PolygonSoup {
  std::vector<TriMesh::Point> positions;
  std::vector<TriMesh::TexCoord2D> uvs;
  std::vector<std::vector<PolygonCorner>> polygons;  // indices already checked by the reader
  std::vector<size_t> polygon_lines;                 // where each polygon is, for messages
};

// Fan-triangulates every polygon, drops degenerate triangles (repeated or
// collinear corners), polygons outside keep_vertices, and (unless strict)
// triangles that would make the mesh non-manifold; with the options, orients
// and drops unreferenced vertices; counts each in `report`.
// `where(line)` formats a location prefix such as "face.obj:12".
// Throws MeshReadError when no usable face remains.
TriMesh build_tri_mesh(const PolygonSoup& soup, const MeshReadOptions& opts, const std::string& file,
                       const std::function<std::string(size_t)>& where, MeshReadReport* report);

}  // namespace furrow

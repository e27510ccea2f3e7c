#include "nodes/mesh_io/obj_reader.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace furrow {

namespace {

struct Corner {
  long v, t;  // 0-based; t = -1 when absent
};

[[noreturn]] void fail(const std::filesystem::path& p, size_t line, const std::string& msg) {
  throw MeshReadError(p.string() + ":" + std::to_string(line) + ": " + msg);
}

// Resolves a 1-based (or negative, relative) OBJ index against `count` items so far.
long resolve(long idx, size_t count) { return idx > 0 ? idx - 1 : idx < 0 ? long(count) + idx : -1; }

double parse_number(const std::string& tok, const std::filesystem::path& p, size_t line) {
  char* end = nullptr;
  double v = std::strtod(tok.c_str(), &end);
  if (end == tok.c_str() || *end != '\0') fail(p, line, "'" + tok + "' is not a number");
  if (!std::isfinite(v)) fail(p, line, "coordinate '" + tok + "' is not finite");
  return v;
}

}  // namespace

TriMesh read_obj(const std::filesystem::path& path, const ObjReadOptions& opts, ObjReport* report) {
  std::ifstream in(path);
  if (!in) throw MeshReadError(path.string() + ": cannot open");
  std::vector<TriMesh::Point> positions;
  std::vector<TriMesh::TexCoord2D> uvs;
  std::vector<std::vector<Corner>> polys;
  std::vector<size_t> poly_lines;
  std::string text;
  size_t line = 0;
  int uv_faces = 0, plain_faces = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    std::istringstream ss(text);
    std::string tag;
    if (!(ss >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      std::string a, b, c;
      if (!(ss >> a >> b >> c)) fail(path, line, "a vertex needs x y z");
      positions.emplace_back(parse_number(a, path, line), parse_number(b, path, line), parse_number(c, path, line));
    } else if (tag == "vt") {
      std::string a, b;
      if (!(ss >> a >> b)) fail(path, line, "a texture coordinate needs u v");
      uvs.emplace_back(parse_number(a, path, line), parse_number(b, path, line));
    } else if (tag == "f") {
      std::vector<Corner> poly;
      std::string tok;
      while (ss >> tok) {
        Corner c{-1, -1};
        size_t s1 = tok.find('/');
        try {
          c.v = resolve(std::stol(tok.substr(0, s1)), positions.size());
          if (s1 != std::string::npos) {
            size_t s2 = tok.find('/', s1 + 1);
            std::string t = tok.substr(s1 + 1, s2 == std::string::npos ? std::string::npos : s2 - s1 - 1);
            if (!t.empty()) c.t = resolve(std::stol(t), uvs.size());
          }
        } catch (const std::logic_error&) {
          fail(path, line, "bad face corner '" + tok + "'");
        }
        if (c.v < 0 || size_t(c.v) >= positions.size())
          fail(path, line, "vertex index in '" + tok + "' is out of range (" + std::to_string(positions.size()) + " vertices so far)");
        if (s1 != std::string::npos && c.t == -1 && tok.find("//") == std::string::npos)
          fail(path, line, "texture index in '" + tok + "' is out of range");
        if (c.t != -1 && (c.t < 0 || size_t(c.t) >= uvs.size()))
          fail(path, line, "texture index in '" + tok + "' is out of range (" + std::to_string(uvs.size()) + " so far)");
        poly.push_back(c);
      }
      if (poly.size() < 3) fail(path, line, "a face needs at least 3 corners");
      bool with_uv = poly[0].t >= 0;
      for (auto& c : poly)
        if ((c.t >= 0) != with_uv) fail(path, line, "some corners of this face have texture coordinates and some do not");
      (with_uv ? uv_faces : plain_faces)++;
      if (uv_faces && plain_faces) fail(path, line, "faces with and without texture coordinates are mixed");
      polys.push_back(std::move(poly));
      poly_lines.push_back(line);
    }
    // vn, o, g, s, usemtl, mtllib, l: not needed for face geometry; ignored.
  }

  ObjReport rep;
  size_t keep = opts.keep_vertices ? std::min(opts.keep_vertices, positions.size()) : positions.size();
  if (opts.keep_vertices > positions.size())
    throw MeshReadError(path.string() + ": asked to keep " + std::to_string(opts.keep_vertices) + " vertices, the file has " +
                        std::to_string(positions.size()));
  TriMesh mesh;
  for (size_t i = 0; i < keep; ++i) mesh.add_vertex(positions[i]);
  const bool has_uv = uv_faces > 0;
  if (has_uv) mesh.request_halfedge_texcoords2D();
  for (size_t p = 0; p < polys.size(); ++p) {
    const auto& poly = polys[p];
    rep.polygons++;
    bool outside = false;
    for (auto& c : poly) outside = outside || size_t(c.v) >= keep;
    if (outside) { rep.dropped_outside++; continue; }
    for (size_t k = 1; k + 1 < poly.size(); ++k) {  // fan triangulation
      const Corner tri[3] = {poly[0], poly[k], poly[k + 1]};
      if (tri[0].v == tri[1].v || tri[1].v == tri[2].v || tri[0].v == tri[2].v) { rep.dropped_degenerate++; continue; }
      auto e1 = positions[size_t(tri[1].v)] - positions[size_t(tri[0].v)];
      auto e2 = positions[size_t(tri[2].v)] - positions[size_t(tri[0].v)];
      if (OpenMesh::cross(e1, e2).norm() == 0.0) { rep.dropped_degenerate++; continue; }
      auto f = mesh.add_face(TriMesh::VertexHandle(int(tri[0].v)), TriMesh::VertexHandle(int(tri[1].v)),
                             TriMesh::VertexHandle(int(tri[2].v)));
      if (!f.is_valid()) {
        if (opts.strict_manifold) fail(path, poly_lines[p], "this face makes the mesh non-manifold");
        rep.dropped_non_manifold++;
        continue;
      }
      rep.triangles++;
      if (has_uv)
        for (auto h : mesh.fh_range(f)) {
          int vi = mesh.to_vertex_handle(h).idx();
          for (auto& c : tri)
            if (c.v == vi) mesh.set_texcoord2D(h, uvs[size_t(c.t)]);
        }
    }
  }
  if (mesh.n_faces() == 0) throw MeshReadError(path.string() + ": no usable faces");
  mesh.update_normals();
  rep.vertices = mesh.n_vertices();
  rep.uvs = uvs.size();
  rep.has_uvs = has_uv;
  if (report) *report = rep;
  return mesh;
}

}  // namespace furrow

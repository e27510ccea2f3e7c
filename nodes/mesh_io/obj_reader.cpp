#include "nodes/mesh_io/obj_reader.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace furrow {

namespace {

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

TriMesh read_obj(const std::filesystem::path& path, const MeshReadOptions& opts, MeshReadReport* report) {
  std::ifstream in(path);
  if (!in) throw MeshReadError(path.string() + ": cannot open");
  PolygonSoup soup;
  auto& positions = soup.positions;
  auto& uvs = soup.uvs;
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
      std::vector<PolygonCorner> poly;
      std::string tok;
      while (ss >> tok) {
        PolygonCorner c;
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
      soup.polygons.push_back(std::move(poly));
      soup.polygon_lines.push_back(line);
    }
    // vn, o, g, s, usemtl, mtllib, l: not needed for face geometry; ignored.
  }
  return build_tri_mesh(soup, opts, path.string(), [&](size_t l) { return path.string() + ":" + std::to_string(l); }, report);
}

}  // namespace furrow

#include "nodes/stages/mesh_io/obj_reader.h"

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
  // The whole token: "1x" is not 1, and a NUL inside it is not its end.
  if (end == tok.c_str() || end != tok.c_str() + tok.size()) fail(p, line, "'" + tok + "' is not a number");
  if (!std::isfinite(v)) fail(p, line, "coordinate '" + tok + "' is not finite");
  return v;
}

// A face corner's index field: an optional sign and digits, nothing else
// ("1.9", "1x" and "2%2" used to read as 1, 1 and 2). Empty gives 0 (absent).
long parse_index(const std::string& field, const std::string& corner, const std::filesystem::path& p, size_t line) {
  if (field.empty()) return 0;
  size_t k = field[0] == '-' || field[0] == '+' ? 1 : 0;
  if (k == field.size()) fail(p, line, "bad face corner '" + corner + "'");
  for (size_t i = k; i < field.size(); ++i)
    if (field[i] < '0' || field[i] > '9') fail(p, line, "bad face corner '" + corner + "': '" + field + "' is not an index");
  try {
    return std::stol(field);
  } catch (const std::logic_error&) {
    fail(p, line, "bad face corner '" + corner + "': index '" + field + "' out of range");
  }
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
        const size_t s1 = tok.find('/');
        const std::string v = tok.substr(0, s1);
        if (v.empty()) fail(path, line, "bad face corner '" + tok + "'");
        c.v = resolve(parse_index(v, tok, path, line), positions.size());
        if (s1 != std::string::npos) {
          const size_t s2 = tok.find('/', s1 + 1);
          const std::string t = tok.substr(s1 + 1, s2 == std::string::npos ? std::string::npos : s2 - s1 - 1);
          if (!t.empty()) c.t = resolve(parse_index(t, tok, path, line), uvs.size());
          if (s2 != std::string::npos) {
            const std::string n = tok.substr(s2 + 1);  // the normal's index: checked, not used
            if (n.find('/') != std::string::npos) fail(path, line, "bad face corner '" + tok + "'");
            parse_index(n, tok, path, line);
          }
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

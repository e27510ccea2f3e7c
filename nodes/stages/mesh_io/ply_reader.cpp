#include "nodes/stages/mesh_io/ply_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

namespace furrow {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_type(const std::string& s, PlyType& t) {
  static const std::pair<const char*, PlyType> names[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},  {"uint8", PlyType::UInt8},
      {"short", PlyType::Int16},   {"int16", PlyType::Int16},     {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},
      {"int", PlyType::Int32},     {"int32", PlyType::Int32},     {"uint", PlyType::UInt32},  {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64}, {"float64", PlyType::Float64}};
  for (const auto& [name, type] : names)
    if (s == name) { t = type; return true; }
  return false;
}

std::pair<double, double> integer_range(PlyType t) {
  switch (t) {
    case PlyType::Int8: return {-128, 127};
    case PlyType::UInt8: return {0, 255};
    case PlyType::Int16: return {-32768, 32767};
    case PlyType::UInt16: return {0, 65535};
    case PlyType::Int32: return {-2147483648.0, 2147483647.0};
    case PlyType::UInt32: return {0, 4294967295.0};
    default: return {-HUGE_VAL, HUGE_VAL};
  }
}

const char* type_name(PlyType t) {
  switch (t) {
    case PlyType::Int8: return "char";
    case PlyType::UInt8: return "uchar";
    case PlyType::Int16: return "short";
    case PlyType::UInt16: return "ushort";
    case PlyType::Int32: return "int";
    case PlyType::UInt32: return "uint";
    case PlyType::Float32: return "float";
    case PlyType::Float64: return "double";
  }
  return "?";
}

// A token for a message: control bytes (a NUL, say) shown as \xNN.
std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char ch : s.substr(0, 40)) out += std::isprint(ch) ? std::string(1, char(ch)) : fmt::format("\\x{:02x}", ch);
  return s.size() > 40 ? out + "..." : out;
}

size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  size_t line = 0;  // its header line, for messages
  std::vector<PlyProperty> props;
};

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

// The body of the file, read value by value in either encoding, knowing
// where it is for messages.
class PlyBody {
 public:
  PlyBody(std::string path, const std::string& bytes, size_t offset, size_t first_line, PlyFormat format)
      : path_(std::move(path)), bytes_(bytes), pos_(offset), line_(first_line), format_(format) {}

  double next(PlyType t) {
    return format_ == PlyFormat::Ascii ? next_ascii(t) : next_binary(t);
  }
  // Ascii: the rest of the record's line must be blank. A value left there
  // means the header's properties and the data disagree; reading on would
  // shift every later record silently.
  void end_record() {
    if (!ascii()) return;
    while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    if (pos_ < bytes_.size() && bytes_[pos_] != '\n')
      throw MeshReadError(where() + ": more values on the line than the header's properties for " + element_);
  }
  // After the last record: nothing but white space may follow (ascii), no
  // byte at all (binary). Either means the header's counts are lower than
  // the data, and part of the mesh would be dropped without a word.
  void expect_end() {
    if (ascii()) skip_space();
    if (pos_ >= bytes_.size()) return;
    throw MeshReadError(ascii() ? fmt::format("{}:{}: data after the last element's records: the header's counts are lower than the file's", path_, line_)
                                : fmt::format("{}: {} bytes after the last element's records: the header's counts are lower than the file's",
                                              path_, bytes_.size() - pos_));
  }
  size_t remaining() const { return bytes_.size() - pos_; }
  // "file:line: face 3" (ascii) or "file: face 3 (byte N)" (binary): the
  // record being read, for messages.
  std::string where() const {
    return format_ == PlyFormat::Ascii ? fmt::format("{}:{}: {} {}", path_, record_line_, element_, record_)
                                       : fmt::format("{}: {} {} (byte {})", path_, element_, record_, pos_);
  }
  size_t record_line() const { return record_line_; }
  bool ascii() const { return format_ == PlyFormat::Ascii; }
  // Names the record about to be read; ascii records start on a new line.
  void start_record(const std::string& element, size_t index) {
    element_ = element;
    record_ = index;
    if (ascii()) skip_space();
    record_line_ = line_;
  }

 private:
  void skip_space() {
    while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) {
      if (bytes_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  double next_ascii(PlyType t) {
    skip_space();
    if (pos_ >= bytes_.size()) throw MeshReadError(where() + ": the file ends before all elements are read");
    size_t end = pos_;
    while (end < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[end]))) ++end;
    const std::string tok = bytes_.substr(pos_, end - pos_);
    char* stop = nullptr;
    const double v = std::strtod(tok.c_str(), &stop);
    if (stop == tok.c_str() || *stop != '\0' || tok.size() != std::strlen(tok.c_str()))
      throw MeshReadError(where() + ": '" + printable(tok) + "' is not a number");
    // An integer property holds an integer its type can hold: "3.5" as a
    // list length, or 999 as a uchar, is a broken file, not a rounding.
    if (t != PlyType::Float32 && t != PlyType::Float64) {
      const auto [lo, hi] = integer_range(t);
      if (v != std::floor(v) || v < lo || v > hi)
        throw MeshReadError(where() + fmt::format(": '{}' is not a {} (an integer from {} to {})", tok, type_name(t), lo, hi));
    }
    pos_ = end;
    return v;
  }
  double next_binary(PlyType t) {
    const size_t n = type_size(t);
    if (pos_ + n > bytes_.size()) throw MeshReadError(where() + ": the file ends before all elements are read");
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    const bool big = format_ == PlyFormat::BinaryBigEndian;
    const bool host_big = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
    if (big != host_big)
      for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    pos_ += n;
    switch (t) {
      case PlyType::Int8: { int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::UInt8: { uint8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::Int16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::UInt16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::Int32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::UInt32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::Float32: { float v; std::memcpy(&v, b, 4); return v; }
      case PlyType::Float64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

  std::string path_;
  const std::string& bytes_;
  size_t pos_;
  size_t line_;
  PlyFormat format_;
  std::string element_;
  size_t record_ = 0, record_line_ = 0;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;
  size_t body_line = 0;  // line number of the first body line (ascii)
};

PlyHeader parse_header(const std::string& file, const std::string& bytes) {
  PlyHeader h;
  size_t pos = 0, line = 0;
  bool have_format = false;
  auto fail = [&](const std::string& msg) -> MeshReadError { return MeshReadError(fmt::format("{}:{}: {}", file, line, msg)); };
  while (true) {
    const size_t nl = bytes.find('\n', pos);
    ++line;
    if (nl == std::string::npos) throw fail("the header has no end_header line");
    std::string text = bytes.substr(pos, nl - pos);
    pos = nl + 1;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    std::istringstream ss(text);
    std::string key;
    ss >> key;
    if (line == 1) {
      if (key != "ply") throw MeshReadError(file + ":1: not a PLY file (it must start with 'ply')");
      continue;
    }
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      std::string f, version;
      ss >> f >> version;
      if (f == "ascii") h.format = PlyFormat::Ascii;
      else if (f == "binary_little_endian") h.format = PlyFormat::BinaryLittleEndian;
      else if (f == "binary_big_endian") h.format = PlyFormat::BinaryBigEndian;
      else throw fail("unknown format '" + f + "' (ascii, binary_little_endian or binary_big_endian)");
      if (version != "1.0") throw fail("unsupported PLY version '" + version + "'");
      have_format = true;
    } else if (key == "element") {
      PlyElement e;
      long long count = -1;
      std::string rest;
      if (!(ss >> e.name >> count) || count < 0 || (ss >> rest)) throw fail("an element needs a name and a count");
      for (const PlyElement& before : h.elements)
        if (before.name == e.name && (e.name == "vertex" || e.name == "face"))
          throw fail(fmt::format("a second '{}' element (the first is on line {}): a mesh has one", e.name, before.line));
      e.count = size_t(count);
      e.line = line;
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) throw fail("a property before any element");
      PlyProperty p;
      std::string type;
      ss >> type;
      if (type == "list") {
        std::string ct, it;
        ss >> ct >> it >> p.name;
        if (!parse_type(ct, p.count_type) || !parse_type(it, p.type)) throw fail("unknown type in 'property list " + ct + " " + it + "'");
        if (p.count_type == PlyType::Float32 || p.count_type == PlyType::Float64) throw fail("a list count must be an integer type");
        p.is_list = true;
      } else {
        ss >> p.name;
        if (!parse_type(type, p.type)) throw fail("unknown property type '" + type + "'");
      }
      if (p.name.empty()) throw fail("a property needs a name");
      h.elements.back().props.push_back(std::move(p));
    } else if (key == "end_header") {
      break;
    } else {
      throw fail("unknown header line '" + key + "'");
    }
  }
  if (!have_format) throw MeshReadError(file + ": the header has no format line");
  h.body_offset = pos;
  h.body_line = line + 1;
  return h;
}

int find_prop(const PlyElement& e, std::initializer_list<const char*> names) {
  for (const char* n : names)
    for (size_t i = 0; i < e.props.size(); ++i)
      if (e.props[i].name == n) return int(i);
  return -1;
}

long as_index(double v, const std::string& where, const std::string& what) {
  if (!(v >= 0) || v != std::floor(v) || v > 2147483647.0) throw MeshReadError(fmt::format("{}: {} {} is not a valid index", where, what, v));
  return long(v);
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshReadError(path.string() + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The element's records must fit in what is left of the file, each taking
// at least its fixed-size values (binary) or a character per value (ascii).
// Checked before anything is allocated for them, so a header claiming 10^12
// records fails at once instead of reserving or looping for minutes.
void check_fits(const PlyElement& e, const PlyBody& body, const std::string& file) {
  size_t least = 0;
  for (const PlyProperty& p : e.props) least += body.ascii() ? 1 : type_size(p.is_list ? p.count_type : p.type);
  if (least == 0 || e.count == 0) return;
  if (e.count > body.remaining() / least)
    throw MeshReadError(fmt::format("{}:{}: element '{}' claims {} records, which cannot fit in the {} bytes left in the file", file,
                                    e.line, e.name, e.count, body.remaining()));
}

// Which of an element's properties Furrow reads, by column.
struct ElementLayout {
  bool is_vertex = false, is_face = false;
  int ix = -1, iy = -1, iz = -1, iu = -1, iv = -1, iidx = -1, itex = -1;
  std::vector<int> extra;  // vertex scalars kept by name
};

// What the records read so far have given.
struct PlyContent {
  PolygonSoup soup;
  VertexScalars scalars;
  bool seen_vertex = false, vertex_uvs = false, corner_uvs = false;
  std::vector<TriMesh::TexCoord2D> per_vertex_uv;
};

ElementLayout layout_of(const PlyElement& e, const std::string& file, PlyContent& c) {
  ElementLayout L;
  L.is_vertex = e.name == "vertex", L.is_face = e.name == "face";
  if (L.is_vertex) {
    c.seen_vertex = true;
    L.ix = find_prop(e, {"x"}), L.iy = find_prop(e, {"y"}), L.iz = find_prop(e, {"z"});
    if (L.ix < 0 || L.iy < 0 || L.iz < 0) throw MeshReadError(file + ": the vertex element needs x, y and z properties");
    L.iu = find_prop(e, {"u", "s", "texture_u", "texture_s"});
    L.iv = find_prop(e, {"v", "t", "texture_v", "texture_t"});
    c.vertex_uvs = L.iu >= 0 && L.iv >= 0;
    for (size_t i = 0; i < e.props.size(); ++i) {
      const auto& n = e.props[i].name;
      const int col = int(i);
      if (col == L.ix || col == L.iy || col == L.iz || col == L.iu || col == L.iv || e.props[i].is_list) continue;
      if (n == "nx" || n == "ny" || n == "nz") continue;  // normals are recomputed
      L.extra.push_back(col);
      c.scalars[n].reserve(e.count);
    }
  } else if (L.is_face) {
    if (!c.seen_vertex) throw MeshReadError(file + ": the face element comes before the vertex element");
    L.iidx = find_prop(e, {"vertex_indices", "vertex_index"});
    if (L.iidx < 0 || !e.props[size_t(L.iidx)].is_list) throw MeshReadError(file + ": the face element needs a vertex_indices list");
    L.itex = find_prop(e, {"texcoord"});
    if (L.itex >= 0 && !e.props[size_t(L.itex)].is_list) L.itex = -1;
    c.corner_uvs = L.itex >= 0;
  }
  return L;
}

// A face record's corners and their texture coordinates into the soup.
void add_face(PlyBody& body, std::vector<PolygonCorner> poly, const std::vector<double>& tex, size_t record, size_t line,
              PlyContent& c) {
  if (c.corner_uvs) {
    if (tex.size() != 2 * poly.size())
      throw MeshReadError(body.where() +
                          fmt::format(": texcoord has {} values for {} corners (needs {})", tex.size(), poly.size(), 2 * poly.size()));
    for (size_t k = 0; k < poly.size(); ++k) {
      if (!std::isfinite(tex[2 * k]) || !std::isfinite(tex[2 * k + 1])) throw MeshReadError(body.where() + ": texture coordinate is not finite");
      poly[k].t = long(c.soup.uvs.size());
      c.soup.uvs.emplace_back(tex[2 * k], tex[2 * k + 1]);
    }
  } else if (c.vertex_uvs) {
    for (auto& corner : poly) corner.t = corner.v;
  }
  c.soup.polygons.push_back(std::move(poly));
  c.soup.polygon_lines.push_back(body.ascii() ? line : record);
}

// One record of element `e`.
void read_record(PlyBody& body, const PlyElement& e, const ElementLayout& L, size_t r, PlyContent& c) {
  body.start_record(e.name, r);
  const size_t line = body.record_line();
  std::vector<PolygonCorner> poly;
  std::vector<double> tex, values;
  double xyz[3] = {0, 0, 0}, uv[2] = {0, 0};
  for (size_t pi = 0; pi < e.props.size(); ++pi) {
    const PlyProperty& p = e.props[pi];
    if (!p.is_list) {
      const double v = body.next(p.type);
      if (!L.is_vertex) continue;
      const int i = int(pi);
      if (i == L.ix || i == L.iy || i == L.iz) {
        if (!std::isfinite(v)) throw MeshReadError(body.where() + fmt::format(": coordinate {} is not finite", v));
        xyz[i == L.ix ? 0 : i == L.iy ? 1 : 2] = v;
      } else if (i == L.iu || i == L.iv) {
        if (!std::isfinite(v)) throw MeshReadError(body.where() + fmt::format(": texture coordinate {} is not finite", v));
        uv[i == L.iu ? 0 : 1] = v;
      } else if (std::find(L.extra.begin(), L.extra.end(), i) != L.extra.end()) {
        c.scalars[p.name].push_back(v);
      }
      continue;
    }
    const double count = body.next(p.count_type);
    const size_t least = body.ascii() ? 1 : type_size(p.type);  // bytes each listed value takes, at the least
    if (count < 0 || count > 1e6 || size_t(count) > body.remaining() / least)
      throw MeshReadError(body.where() + fmt::format(": list length {} is not valid (the file has {} bytes left)", count, body.remaining()));
    values.resize(size_t(count));
    for (auto& v : values) v = body.next(p.type);
    if (L.is_face && int(pi) == L.iidx) {
      if (values.size() < 3) throw MeshReadError(body.where() + ": a face needs at least 3 corners");
      for (double v : values) {
        PolygonCorner corner;
        corner.v = as_index(v, body.where(), "vertex index");
        if (size_t(corner.v) >= c.soup.positions.size())
          throw MeshReadError(body.where() + fmt::format(": vertex index {} is out of range ({} vertices)", corner.v, c.soup.positions.size()));
        poly.push_back(corner);
      }
    } else if (L.is_face && int(pi) == L.itex) {
      tex = values;
    }
  }
  body.end_record();
  if (L.is_vertex) {
    c.soup.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
    if (c.vertex_uvs) c.per_vertex_uv.emplace_back(uv[0], uv[1]);
  } else if (L.is_face) {
    add_face(body, std::move(poly), tex, r, line, c);
  }
}

}  // namespace

TriMesh read_ply(const std::filesystem::path& path, const MeshReadOptions& opts, MeshReadReport* report,
                 VertexScalars* vertex_scalars) {
  const std::string file = path.string();
  const std::string bytes = read_bytes(path);
  const PlyHeader header = parse_header(file, bytes);
  PlyBody body(file, bytes, header.body_offset, header.body_line, header.format);
  PlyContent c;
  for (const PlyElement& e : header.elements) {
    check_fits(e, body, file);
    const ElementLayout L = layout_of(e, file, c);
    if (e.props.empty()) continue;  // records of nothing: no bytes to read
    for (size_t r = 0; r < e.count; ++r) read_record(body, e, L, r, c);
  }
  body.expect_end();
  if (!c.seen_vertex) throw MeshReadError(file + ": no vertex element");
  if (!c.corner_uvs && c.vertex_uvs) c.soup.uvs = c.per_vertex_uv;
  const bool ascii = header.format == PlyFormat::Ascii;
  MeshReadReport rep;
  TriMesh mesh = build_tri_mesh(
      c.soup, opts, file,
      [&](size_t l) { return ascii ? fmt::format("{}:{}", file, l) : fmt::format("{}: face {}", file, l); }, &rep);
  if (report) *report = rep;
  if (vertex_scalars) {
    const std::vector<size_t>& from = rep.source_vertex;
    for (auto& [name, v] : c.scalars) {
      if (!from.empty()) {  // drop_unreferenced moved the vertices
        std::vector<double> moved(from.size());
        for (size_t i = 0; i < from.size(); ++i) moved[i] = v[from[i]];
        v.swap(moved);
      }
      v.resize(mesh.n_vertices());  // keep_vertices may cut
    }
    *vertex_scalars = std::move(c.scalars);
  }
  return mesh;
}

}  // namespace furrow

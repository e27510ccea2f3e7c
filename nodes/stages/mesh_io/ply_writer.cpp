#include "nodes/stages/mesh_io/ply_writer.h"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "base/io/atomic_file.h"

namespace furrow {

namespace {

// Appends a value in little-endian byte order, whatever the host's.
template <class T>
void put_le(std::string& out, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

}  // namespace

std::string ply_bytes(const TriMesh& mesh, const PlyWriteOptions& opts) {
  const bool uv = mesh.has_halfedge_texcoords2D();
  for (const auto& [name, values] : opts.vertex_scalars) {
    if (name.empty() || name.find_first_of(" \t\r\n") != std::string::npos)
      throw std::invalid_argument(fmt::format("PLY property name '{}' must be one word", name));
    if (values.size() != mesh.n_vertices())
      throw std::invalid_argument(fmt::format("PLY property '{}' has {} values for {} vertices", name, values.size(), mesh.n_vertices()));
  }
  std::string out = fmt::format("ply\nformat {} 1.0\ncomment written by furrow\nelement vertex {}\n",
                                opts.binary ? "binary_little_endian" : "ascii", mesh.n_vertices());
  out += "property double x\nproperty double y\nproperty double z\n";
  for (const auto& [name, _] : opts.vertex_scalars) out += fmt::format("property double {}\n", name);
  out += fmt::format("element face {}\nproperty list uchar int vertex_indices\n", mesh.n_faces());
  if (uv) out += "property list uchar float texcoord\n";
  out += "end_header\n";

  for (auto v : mesh.vertices()) {
    const auto q = mesh.point(v);
    if (opts.binary) {
      for (int k = 0; k < 3; ++k) put_le<double>(out, q[k]);
      for (const auto& [_, values] : opts.vertex_scalars) put_le<double>(out, values[size_t(v.idx())]);
    } else {
      out += fmt::format("{} {} {}", q[0], q[1], q[2]);
      for (const auto& [_, values] : opts.vertex_scalars) out += fmt::format(" {}", values[size_t(v.idx())]);
      out += '\n';
    }
  }
  for (auto f : mesh.faces()) {
    if (opts.binary) {
      put_le<uint8_t>(out, 3);
      for (auto h : mesh.fh_range(f)) put_le<int32_t>(out, mesh.to_vertex_handle(h).idx());
      if (uv) {
        put_le<uint8_t>(out, 6);
        for (auto h : mesh.fh_range(f)) {
          const auto t = mesh.texcoord2D(h);
          put_le<float>(out, float(t[0]));
          put_le<float>(out, float(t[1]));
        }
      }
    } else {
      out += "3";
      for (auto h : mesh.fh_range(f)) out += fmt::format(" {}", mesh.to_vertex_handle(h).idx());
      if (uv) {
        out += " 6";
        for (auto h : mesh.fh_range(f)) {
          const auto t = mesh.texcoord2D(h);
          out += fmt::format(" {} {}", float(t[0]), float(t[1]));
        }
      }
      out += '\n';
    }
  }
  return out;
}

void write_ply(const std::filesystem::path& path, const TriMesh& mesh, const PlyWriteOptions& opts) {
  write_file_atomic(path, ply_bytes(mesh, opts));
}

}  // namespace furrow

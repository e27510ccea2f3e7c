#include "nodes/stages/mesh_io/obj_writer.h"

#include <fmt/format.h>

#include "base/io/atomic_file.h"

namespace furrow {

std::string obj_text(const TriMesh& mesh) {
  std::string out = "# written by furrow\n";
  for (auto v : mesh.vertices()) {
    auto q = mesh.point(v);
    out += fmt::format("v {} {} {}\n", q[0], q[1], q[2]);
  }
  const bool uv = mesh.has_halfedge_texcoords2D();
  if (uv)
    for (auto f : mesh.faces())
      for (auto h : mesh.fh_range(f)) {
        auto t = mesh.texcoord2D(h);
        out += fmt::format("vt {} {}\n", t[0], t[1]);
      }
  size_t corner = 1;
  for (auto f : mesh.faces()) {
    out += "f";
    for (auto h : mesh.fh_range(f)) {
      const int vi = mesh.to_vertex_handle(h).idx() + 1;
      out += uv ? fmt::format(" {}/{}", vi, corner++) : fmt::format(" {}", vi);
    }
    out += "\n";
  }
  return out;
}

void write_obj(const std::filesystem::path& path, const TriMesh& mesh) { write_file_atomic(path, obj_text(mesh)); }

}  // namespace furrow

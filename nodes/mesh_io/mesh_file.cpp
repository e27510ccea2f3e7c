#include "nodes/mesh_io/mesh_file.h"

#include <algorithm>
#include <cctype>

#include "nodes/mesh_io/obj_reader.h"
#include "nodes/mesh_io/obj_writer.h"
#include "nodes/mesh_io/ply_reader.h"
#include "nodes/mesh_io/ply_writer.h"

namespace furrow {

namespace {
std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}
}  // namespace

TriMesh read_mesh(const std::filesystem::path& path, const MeshReadOptions& opts, MeshReadReport* report,
                  VertexScalars* vertex_scalars) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") {
    if (vertex_scalars) vertex_scalars->clear();
    return read_obj(path, opts, report);
  }
  if (ext == ".ply") return read_ply(path, opts, report, vertex_scalars);
  throw MeshReadError(path.string() + ": unknown mesh format '" + ext + "' (.obj or .ply)");
}

void write_mesh(const std::filesystem::path& path, const TriMesh& mesh, const VertexScalars& vertex_scalars, bool ply_ascii) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return write_obj(path, mesh);
  if (ext == ".ply") {
    PlyWriteOptions o;
    o.binary = !ply_ascii;
    o.vertex_scalars = vertex_scalars;
    return write_ply(path, mesh, o);
  }
  throw std::invalid_argument(path.string() + ": a mesh is written as .obj or .ply, not '" + ext + "'");
}

}  // namespace furrow

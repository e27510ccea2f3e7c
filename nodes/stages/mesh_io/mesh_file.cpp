#include "nodes/stages/mesh_io/mesh_file.h"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "base/io/file_extension.h"
#include "nodes/stages/mesh_io/gltf_reader.h"
#include "nodes/stages/mesh_io/obj_reader.h"
#include "nodes/stages/mesh_io/obj_writer.h"
#include "nodes/stages/mesh_io/ply_reader.h"
#include "nodes/stages/mesh_io/ply_writer.h"

namespace furrow {

namespace {

// A glTF scene as one mesh; its morph targets as vertex scalars
// morph_NAME_x, _y, _z (mesh.load makes each a vector property morph_NAME).
TriMesh read_gltf_mesh(const std::filesystem::path& path, const MeshReadOptions& opts, MeshReadReport* report,
                       VertexScalars* vertex_scalars) {
  GltfScene s = read_gltf(path);
  MeshReadReport rep;
  TriMesh mesh = build_tri_mesh(s.soup, opts, path.string(), s.where, &rep);
  rep.warnings = s.warnings;
  if (vertex_scalars) {
    vertex_scalars->clear();
    const std::vector<size_t>& from = rep.source_vertex;
    for (size_t k = 0; k < s.morph_names.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        std::vector<double> v(mesh.n_vertices());
        for (size_t i = 0; i < v.size(); ++i) v[i] = s.morph_deltas[k][from.empty() ? i : from[i]][c];
        (*vertex_scalars)[fmt::format("{}{}_{}", kMorphPrefix, s.morph_names[k], "xyz"[c])] = std::move(v);
      }
  }
  if (report) *report = rep;
  return mesh;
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
  if (ext == ".glb" || ext == ".gltf") return read_gltf_mesh(path, opts, report, vertex_scalars);
  throw MeshReadError(path.string() + ": unknown mesh format '" + ext + "' (.obj, .ply, .glb or .gltf)");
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

#pragma once
// One entry point for mesh files, by extension (.obj or .ply, any case):
//
//   MeshReadReport rep;
//   VertexScalars extra;                       // PLY vertex properties, by name
//   TriMesh m = read_mesh("scan.ply", {}, &rep, &extra);
//   write_mesh("copy.obj", m);                 // OBJ keeps UVs, not the scalars
#include <filesystem>

#include "nodes/mesh_io/polygon_soup.h"

namespace furrow {

// Throws MeshReadError for an unknown extension or a broken file.
TriMesh read_mesh(const std::filesystem::path& path, const MeshReadOptions& opts = {}, MeshReadReport* report = nullptr,
                  VertexScalars* vertex_scalars = nullptr);

// .obj (ascii, per-corner vt) or .ply (binary unless ply_ascii); the scalars
// go into PLY only. Atomic: a temporary beside the file, then a rename.
void write_mesh(const std::filesystem::path& path, const TriMesh& mesh, const VertexScalars& vertex_scalars = {},
                bool ply_ascii = false);

}  // namespace furrow

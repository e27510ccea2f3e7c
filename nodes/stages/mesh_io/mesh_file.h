#pragma once
// One entry point for mesh files, by extension (.obj, .ply, .glb or .gltf,
// any case; a glTF scene's morph targets come as vertex scalars
// morph_NAME_x/_y/_z, its clips from gltf_reader.h):
//
//   MeshReadReport rep;
//   VertexScalars extra;                       // PLY vertex properties, by name
//   TriMesh m = read_mesh("scan.ply", {}, &rep, &extra);
//   write_mesh("copy.obj", m);                 // OBJ keeps UVs, not the scalars
#include <filesystem>

#include "nodes/stages/mesh_io/polygon_soup.h"

namespace furrow {

// The prefix of a morph target's vertex property (morph_jawOpen: each
// vertex's offset at weight 1).
inline constexpr const char* kMorphPrefix = "morph_";

// Throws MeshReadError for an unknown extension or a broken file.
TriMesh read_mesh(const std::filesystem::path& path, const MeshReadOptions& opts = {}, MeshReadReport* report = nullptr,
                  VertexScalars* vertex_scalars = nullptr);

// .obj (ascii, per-corner vt) or .ply (binary unless ply_ascii); the scalars
// go into PLY only. Atomic: a temporary beside the file, then a rename.
void write_mesh(const std::filesystem::path& path, const TriMesh& mesh, const VertexScalars& vertex_scalars = {},
                bool ply_ascii = false);

}  // namespace furrow

#pragma once
// Stanford PLY reader for face meshes: ascii, binary_little_endian and
// binary_big_endian; every PLY scalar type under its old and new names.
// Positions from vertex x/y/z; UVs per face corner from a face `texcoord`
// list (MeshLab's convention, which keeps UV seams) or else per vertex from
// u/v, s/t or texture_u/texture_v; polygons fan-triangulated; other vertex
// scalars returned by name; unknown elements and properties skipped.
#include <filesystem>

#include "nodes/stages/mesh_io/polygon_soup.h"

namespace furrow {

// Throws MeshReadError naming the file and the line (ascii, header) or the
// element record and byte offset (binary) of the problem: a bad header,
// truncated data, NaN/Inf coordinates, non-integral or out-of-range indices,
// a texcoord list whose length does not match its face.
TriMesh read_ply(const std::filesystem::path& path, const MeshReadOptions& opts = {}, MeshReadReport* report = nullptr,
                 VertexScalars* vertex_scalars = nullptr);

}  // namespace furrow

#pragma once
// Stanford PLY writer: binary_little_endian (default) or ascii; positions as
// double, named per-vertex scalars as double properties, triangles as
// `vertex_indices`, and per-corner UVs as a face `texcoord` list of float
// (MeshLab's convention), so UV seams survive the round trip.
#include <filesystem>
#include <string>

#include "nodes/stages/mesh_io/polygon_soup.h"

namespace furrow {

struct PlyWriteOptions {
  bool binary = true;
  // Extra per-vertex properties (one value per vertex, names without spaces).
  VertexScalars vertex_scalars;
};

std::string ply_bytes(const TriMesh& mesh, const PlyWriteOptions& opts = {});
// Writes through a temporary file and a rename, so readers never see half a file.
void write_ply(const std::filesystem::path& path, const TriMesh& mesh, const PlyWriteOptions& opts = {});

}  // namespace furrow

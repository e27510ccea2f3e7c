#pragma once
// Wavefront OBJ reader for face meshes: positions, per-corner texture
// coordinates (`vt` indexed independently of `v`, so UV seams and permuted
// layouts such as MediaPipe's survive), polygons fan-triangulated, negative
// (relative) indices, and checks that name the file and line of the problem.
#include <filesystem>

#include "nodes/stages/mesh_io/polygon_soup.h"

namespace furrow {

// Throws MeshReadError("path:line: ...") for unreadable files, bad numbers,
// NaN/Inf coordinates, out-of-range indices, or mixed UV/no-UV faces.
TriMesh read_obj(const std::filesystem::path& path, const MeshReadOptions& opts = {}, MeshReadReport* report = nullptr);

}  // namespace furrow
